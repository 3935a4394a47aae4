#include "elf_writer.h"

#include <cstring>
#include <fstream>
#include <stdexcept>

namespace gleanmer::cpu::differential {

namespace {

void put16(std::vector<std::uint8_t>& out, std::size_t at, std::uint16_t v) {
  out[at] = static_cast<std::uint8_t>(v);
  out[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::vector<std::uint8_t>& out, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k)
    out[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}

}  // namespace

void writeElf(const std::string& path, std::uint32_t base, std::uint32_t entry,
              const std::vector<std::uint8_t>& bytes) {
  constexpr std::uint32_t kEhSize = 52, kPhSize = 32, kDataOffset = 0x1000;
  std::vector<std::uint8_t> out(kDataOffset, 0);
  const std::uint8_t ident[] = {0x7F, 'E', 'L', 'F', 1 /*ELFCLASS32*/, 1 /*LSB*/, 1 /*version*/};
  std::memcpy(out.data(), ident, sizeof(ident));
  put16(out, 16, 2);    // ET_EXEC
  put16(out, 18, 243);  // EM_RISCV
  put32(out, 20, 1);
  put32(out, 24, entry);
  put32(out, 28, kEhSize);  // e_phoff
  put32(out, 32, 0);        // e_shoff
  put32(out, 36, 0x1);      // e_flags: RVC
  put16(out, 40, kEhSize);
  put16(out, 42, kPhSize);
  put16(out, 44, 1);  // e_phnum
  put16(out, 46, 40);
  const std::size_t ph = kEhSize;
  put32(out, ph + 0, 1);  // PT_LOAD
  put32(out, ph + 4, kDataOffset);
  put32(out, ph + 8, base);
  put32(out, ph + 12, base);
  put32(out, ph + 16, static_cast<std::uint32_t>(bytes.size()));
  put32(out, ph + 20, static_cast<std::uint32_t>(bytes.size()));
  put32(out, ph + 24, 7);  // PF_R | PF_W | PF_X
  put32(out, ph + 28, 0x1000);
  out.insert(out.end(), bytes.begin(), bytes.end());
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
  if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace gleanmer::cpu::differential
