#pragma once
// An extra memory a command line adds for programs linked outside the SoC's own memories
// (riscv-tests at 0x8000_0000): `--memory BASE:SIZE` of gleanmer-vp and gleanmer-cpu-tb.

#include <cstdint>
#include <string>

namespace gleanmer::cpu {

// The largest extra memory: it is allocated on the host up front, so a typo such as
// 0x80000000:0xffffffff is refused before allocating rather than after gigabytes.
inline constexpr std::uint64_t kMaxExtraMemoryBytes = std::uint64_t{1} << 30;  // 1 GB

struct ExtraMemory {
  std::uint64_t base = 0;
  std::uint64_t size = 0;
};

// Parses "BASE:SIZE" (hex or decimal, SIZE may end in K or M). Throws config::ConfigError
// (one line quoting the text) if it is malformed, empty, larger than kMaxExtraMemoryBytes or
// ends beyond the 32-bit address space.
ExtraMemory parseExtraMemory(const std::string& text);

}  // namespace gleanmer::cpu
