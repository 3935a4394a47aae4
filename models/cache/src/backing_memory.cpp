#include "gleanmer/cache/backing_memory.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace gleanmer::cache {

namespace {

constexpr std::uint64_t kPageBytes = 4096;  // an AXI burst never crosses 4 KB
constexpr std::uint64_t kMaxBeats = 256;    // AXI-4 INCR

}  // namespace

const char* burstKindName(BurstKind k) {
  switch (k) {
    case BurstKind::kFill:
      return "fill";
    case BurstKind::kWriteBack:
      return "write_back";
    case BurstKind::kWriteThrough:
      return "write_through";
    case BurstKind::kUncachedRead:
      return "uncached_read";
    case BurstKind::kUncachedWrite:
      return "uncached_write";
  }
  return "?";
}

HostBackingMemory::HostBackingMemory(std::uint32_t capacity_bytes, const HostMemoryTiming& timing)
    : capacity_(capacity_bytes), timing_(timing) {
  const std::uint32_t w = timing.bus_width_bytes;
  if (w == 0 || w > 64 || (w & (w - 1)) != 0) {
    throw CacheConfigError("memory.bus_width_bytes = " + std::to_string(w) +
                           " is not a power of two in [1, 64]");
  }
  const std::uint32_t word = timing.memory_word_bytes;
  if ((word & (word - 1)) != 0) {
    throw CacheConfigError("memory.word_bytes = " + std::to_string(word) +
                           " is not a power of two (or 0)");
  }
  width_shift_ = 0;
  while ((1u << width_shift_) < w)
    ++width_shift_;
}

Cycles HostBackingMemory::burstCycles(std::uint32_t off, std::uint32_t n, bool write) const {
  if (n == 0) return 0;
  const std::uint64_t w = timing_.bus_width_bytes;
  std::uint64_t pos = off;
  const std::uint64_t end = static_cast<std::uint64_t>(off) + n;
  Cycles cycles = timing_.arbitration_cycles;
  std::uint64_t all_beats = 0;
  while (pos < end) {
    const std::uint64_t page_end = std::min(end, (pos / kPageBytes + 1) * kPageBytes);
    const std::uint64_t beats = ((pos % w) + (page_end - pos) + w - 1) >> width_shift_;
    const std::uint64_t bursts = (beats + kMaxBeats - 1) / kMaxBeats;
    cycles += bursts * (timing_.address_phase_cycles + timing_.response_cycles) + beats;
    all_beats += beats;
    pos = page_end;
  }
  const std::uint64_t word = timing_.memory_word_bytes;
  if (word != 0 && word < w) {
    const std::uint64_t words = (off % word + n + word - 1) / word;
    if (words > all_beats) cycles += words - all_beats;
  }
  return cycles + (write ? timing_.write_latency_cycles : timing_.read_latency_cycles);
}

void HostBackingMemory::checkRange(std::uint32_t off, std::uint32_t n, const char* what) const {
  if (static_cast<std::uint64_t>(off) + n > capacity_) {
    throw std::out_of_range(std::string("host backing memory: ") + what + " of " +
                            std::to_string(n) + " B at offset " + std::to_string(off) +
                            " is beyond the capacity of " + std::to_string(capacity_) + " B");
  }
}

void HostBackingMemory::grow(std::uint64_t need) {
  std::uint64_t size = bytes_.size() < 4096 ? 4096 : bytes_.size();
  while (size < need)
    size *= 2;
  size = std::min<std::uint64_t>(size, capacity_);
  bytes_.resize(static_cast<std::size_t>(size), 0);
}

void HostBackingMemory::peek(std::uint32_t off, void* dst, std::uint32_t n) const {
  if (n == 0) return;
  checkRange(off, n, "peek");
  auto* out = static_cast<std::uint8_t*>(dst);
  const std::uint64_t have = bytes_.size();
  const std::uint64_t end = static_cast<std::uint64_t>(off) + n;
  const std::uint64_t copy_end = std::min(end, have);
  std::uint64_t copied = 0;
  if (off < copy_end) {
    copied = copy_end - off;
    std::memcpy(out, bytes_.data() + off, static_cast<std::size_t>(copied));
  }
  if (copied < n) std::memset(out + copied, 0, static_cast<std::size_t>(n - copied));
}

void HostBackingMemory::poke(std::uint32_t off, const void* src, std::uint32_t n) {
  if (n == 0) return;
  checkRange(off, n, "poke");
  const std::uint64_t end = static_cast<std::uint64_t>(off) + n;
  if (end > bytes_.size()) grow(end);
  std::memcpy(bytes_.data() + off, src, n);
}

Cycles HostBackingMemory::readBurst(std::uint32_t off, void* dst, std::uint32_t n,
                                    const BurstInfo&) {
  peek(off, dst, n);
  const Cycles c = burstCycles(off, n, false);
  stats_.read_bursts += 1;
  stats_.read_bytes += n;
  stats_.read_cycles += c;
  return c;
}

Cycles HostBackingMemory::writeBurst(std::uint32_t off, const void* src, std::uint32_t n,
                                     const BurstInfo&) {
  poke(off, src, n);
  const Cycles c = burstCycles(off, n, true);
  stats_.write_bursts += 1;
  stats_.write_bytes += n;
  stats_.write_cycles += c;
  return c;
}

}  // namespace gleanmer::cache
