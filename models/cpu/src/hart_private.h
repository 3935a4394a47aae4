#pragma once
// Definitions shared by the Hart's source files (hart*.cpp): small helpers and the functions the
// interpreter (hart_execute.cpp) calls on its hot paths, kept inline so that splitting the hart
// into files by concern costs no speed.

#include <cstdint>
#include <cstdio>
#include <string>

#include "gleanmer/cpu/hart.h"

namespace gleanmer::cpu {

inline std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", v);
  return buf;
}

// Called by every store that hits a cached code page (self-modifying code).
inline void Hart::invalidateSlots(std::uint32_t addr, unsigned size) {
  // Halfwords from the one before addr (a 32-bit instruction starting there overlaps addr) up to
  // the last stored byte.
  const std::uint32_t start = (addr & ~1u) - 2u;
  const unsigned count = (size + (addr & 1u) + 1u) / 2u + 1u;
  for (unsigned i = 0; i < count; ++i) {
    const std::uint32_t a = start + 2u * i;
    if (CodePage* p = page_table_[a >> kPageShift]) {
      p->slots[(a & (kPageSize - 1)) >> 1].op = Op::kNotDecoded;
    }
  }
}

}  // namespace gleanmer::cpu
