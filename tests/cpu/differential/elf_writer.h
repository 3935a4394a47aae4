#pragma once
// A minimal ELF32 RISC-V executable: one PT_LOAD (RWX) holding a flat image, no sections.
// Enough for QEMU's -kernel and the project's ELF loader.

#include <cstdint>
#include <string>
#include <vector>

namespace gleanmer::cpu::differential {

// Throws std::runtime_error if the file cannot be written.
void writeElf(const std::string& path, std::uint32_t base, std::uint32_t entry,
              const std::vector<std::uint8_t>& bytes);

}  // namespace gleanmer::cpu::differential
