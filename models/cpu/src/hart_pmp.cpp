// Hart: physical memory protection (docs/decisions/0032-pmp.md). In machine mode only locked
// entries restrict accesses.
#include <stdexcept>
#include <string>

#include "hart_private.h"

namespace gleanmer::cpu {

void Hart::configurePmp(std::uint32_t entries, std::uint32_t granularity) {
  if (entries > pmp::kMaxEntries || granularity > 29) {
    throw std::invalid_argument("PMP: " + std::to_string(entries) + " entries, granularity " +
                                std::to_string(granularity) +
                                ": must be 0..16 entries and G 0..29");
  }
  pmp_entries_ = entries;
  pmp_granularity_ = granularity;
  pmpcfg_.fill(0);
  pmpaddr_.fill(0);
  pmpChanged();
}

std::uint32_t Hart::pmpaddrRead(unsigned i) const {
  std::uint32_t v = pmpaddr_[i];
  const std::uint32_t g = pmp_granularity_;
  const std::uint8_t a = pmpcfg_[i] & pmp::kA;
  // Priv. spec 3.7.1.1: with G >= 2, NAPOT reads bits G-2..0 as ones; with G >= 1, OFF and TOR
  // read bits G-1..0 as zeros. The stored bits are kept either way.
  if (g >= 2 && a == pmp::kNapot) v |= (1u << (g - 1)) - 1u;
  if (g >= 1 && (a == pmp::kOff || a == pmp::kTor)) v &= ~((1u << g) - 1u);
  return v;
}

void Hart::pmpcfgWrite(unsigned reg, std::uint32_t value) {
  for (unsigned j = 0; j < 4; ++j) {
    const unsigned i = reg * 4 + j;
    if (i >= pmp_entries_ || (pmpcfg_[i] & pmp::kL) != 0) continue;  // locked: ignored
    auto b = static_cast<std::uint8_t>((value >> (8 * j)) &
                                       (pmp::kR | pmp::kW | pmp::kX | pmp::kA | pmp::kL));
    if ((b & pmp::kW) != 0 && (b & pmp::kR) == 0) b &= static_cast<std::uint8_t>(~pmp::kW);
    if (pmp_granularity_ >= 1 && (b & pmp::kA) == pmp::kNa4) b |= pmp::kNapot;
    pmpcfg_[i] = b;
  }
}

void Hart::pmpaddrWrite(unsigned i, std::uint32_t value) {
  if (i >= pmp_entries_ || (pmpcfg_[i] & pmp::kL) != 0) return;
  if (i + 1 < pmp_entries_ && (pmpcfg_[i + 1] & pmp::kL) != 0 &&
      (pmpcfg_[i + 1] & pmp::kA) == pmp::kTor) {
    return;  // the top of a locked TOR entry's range
  }
  pmpaddr_[i] = value;
}

void Hart::pmpChanged() {
  bool active = false;
  for (unsigned i = 0; i < pmp_entries_; ++i) {
    if ((pmpcfg_[i] & pmp::kL) != 0 && (pmpcfg_[i] & pmp::kA) != pmp::kOff) active = true;
  }
  if (active || pmp_active_) {
    // Cached decodes passed the fetch check of the old configuration; the DMI fast windows
    // skip the check altogether.
    flushCodeCache();
    rd_ = FastWindow{};
    wr_ = FastWindow{};
  }
  pmp_active_ = active;
}

bool Hart::pmpAllows(std::uint32_t addr, unsigned len, AccessType type) const {
  // Only locked entries can deny an M-mode access. (A partial match fails whatever the entry,
  // but the hart's accesses lie inside one aligned word and regions are multiples of 4 bytes.)
  if (!pmp_active_) return true;
  const std::uint64_t lo_a = addr;
  const std::uint64_t hi_a = lo_a + len;
  const std::uint64_t tor_mask = ~((std::uint64_t{1} << pmp_granularity_) - 1u);
  std::uint64_t prev_top = 0;
  for (unsigned i = 0; i < pmp_entries_; ++i) {
    const std::uint8_t cfg = pmpcfg_[i];
    const std::uint64_t raw = pmpaddr_[i];
    const std::uint64_t bottom = prev_top;
    prev_top = (raw & tor_mask) << 2;
    std::uint64_t lo = 0;
    std::uint64_t hi = 0;
    switch (cfg & pmp::kA) {
      case pmp::kOff:
        continue;
      case pmp::kTor:
        lo = bottom;
        hi = prev_top;
        break;
      case pmp::kNa4:
        lo = raw << 2;
        hi = lo + 4;
        break;
      default: {  // NAPOT: trailing ones give the size
        const std::uint64_t v = pmpaddrRead(i);
        const std::uint64_t ones = v ^ (v + 1);
        lo = (v & ~ones) << 2;
        hi = lo + ((ones + 1) << 2);
        break;
      }
    }
    if (hi_a <= lo || lo_a >= hi) continue;    // no byte matches (or an empty TOR range)
    if (lo_a < lo || hi_a > hi) return false;  // matches some bytes only
    if ((cfg & pmp::kL) == 0) return true;     // M-mode ignores unlocked entries
    const std::uint8_t need = type == AccessType::kFetch  ? pmp::kX
                              : type == AccessType::kLoad ? pmp::kR
                                                          : pmp::kW;
    return (cfg & need) != 0;
  }
  return true;
}

}  // namespace gleanmer::cpu
