#pragma once
// The memory behind the Gaussian cache: in the VP, the 512 KB global buffer reached over AXI;
// in tests and the fast kernel-free mode, a host byte vector with a fixed latency model.
//
// The cache calls readBurst/writeBurst for line fills, write-backs, write-throughs and uncached
// accesses; each call is one burst (the adaptor may split it into legal AXI bursts) and returns
// its latency in cycles of the requester's clock. BurstInfo tells the adaptor who asked and at
// which local time the burst is issued, so it can put the request on the bus at the right time
// (docs/cache.md "The SystemC adaptor").
//
// peek/poke are debug accesses (transport_dbg): untimed, never counted.

#include <cstdint>
#include <vector>

#include "gleanmer/cache/cache_config.h"

namespace gleanmer::cache {

enum class BurstKind {
  kFill,           // a missing line is read from memory (line_bytes, line-aligned)
  kWriteBack,      // a dirty line is written back on eviction or flush (line_bytes, aligned)
  kWriteThrough,   // the bytes of a write (write-through policy), one burst per line touched
  kUncachedRead,   // no cache (capacity 0): the access itself, at its own size
  kUncachedWrite,  // no cache, or a write miss without write-allocate
};
const char* burstKindName(BurstKind k);

struct BurstInfo {
  RequesterId requester = 0;
  Cycles issue = 0;  // requester-local time (cycles) at which the burst is issued
  BurstKind kind = BurstKind::kFill;
};

class BackingMemory {
 public:
  virtual ~BackingMemory() = default;
  // Bytes addressable from offset 0.
  virtual std::uint32_t capacity() const = 0;
  // Bytes of one bus beat: the size of a single-beat transaction (UncachedAccess::kSingle).
  virtual std::uint32_t busWidthBytes() const = 0;
  // One burst of n > 0 bytes at [off, off + n) (the cache never passes a range beyond capacity).
  // Returns its latency in cycles of the requester's clock.
  virtual Cycles readBurst(std::uint32_t off, void* dst, std::uint32_t n,
                           const BurstInfo& info) = 0;
  virtual Cycles writeBurst(std::uint32_t off, const void* src, std::uint32_t n,
                            const BurstInfo& info) = 0;
  // Untimed debug accesses.
  virtual void peek(std::uint32_t off, void* dst, std::uint32_t n) const = 0;
  virtual void poke(std::uint32_t off, const void* src, std::uint32_t n) = 0;
};

// Fixed latency model of HostBackingMemory, the same arithmetic as the AXI router
// (models/bus/bus_timing.h) and the global buffer (models/bus/sram.h) for an uncontended bus:
//   cycles = arbitration_cycles
//          + sum over AXI bursts of (address_phase_cycles + beats + response_cycles)
//          + read/write latency + SRAM word stall
// where the transfer is cut at 4 KB boundaries and into bursts of at most 256 beats, a burst of
// n bytes at `off` has ceil((off % bus_width + n) / bus_width) beats, and the stall is the
// memory's words beyond one per beat: max(0, ceil((off % word + n) / word) - beats) when the
// memory's word is narrower than the bus. The defaults are the platform's router and global
// buffer.
struct HostMemoryTiming {
  std::uint32_t bus_width_bytes = 8;  // power of two, 1..64
  std::uint32_t address_phase_cycles = 1;
  std::uint32_t arbitration_cycles = 1;
  std::uint32_t response_cycles = 1;
  std::uint32_t read_latency_cycles = 1;
  std::uint32_t write_latency_cycles = 1;
  std::uint32_t memory_word_bytes = 8;  // power of two; 0 = as wide as the bus
};

struct HostMemoryStats {
  std::uint64_t read_bursts = 0;
  std::uint64_t write_bursts = 0;
  std::uint64_t read_bytes = 0;
  std::uint64_t write_bytes = 0;
  std::uint64_t read_cycles = 0;
  std::uint64_t write_cycles = 0;
};

// Host bytes behind the cache. Memory is committed as it is written (the capacity is a limit,
// not an allocation); bytes never written read as 0.
class HostBackingMemory final : public BackingMemory {
 public:
  // Throws CacheConfigError for an invalid timing (bus width not a power of two in 1..64,
  // memory word not 0 or a power of two).
  explicit HostBackingMemory(std::uint32_t capacity_bytes = 512u * 1024u,
                             const HostMemoryTiming& timing = {});

  std::uint32_t capacity() const override { return capacity_; }
  std::uint32_t busWidthBytes() const override { return timing_.bus_width_bytes; }
  Cycles readBurst(std::uint32_t off, void* dst, std::uint32_t n, const BurstInfo& info) override;
  Cycles writeBurst(std::uint32_t off, const void* src, std::uint32_t n,
                    const BurstInfo& info) override;
  void peek(std::uint32_t off, void* dst, std::uint32_t n) const override;
  void poke(std::uint32_t off, const void* src, std::uint32_t n) override;

  // The latency model above, for a burst of n bytes at off.
  Cycles burstCycles(std::uint32_t off, std::uint32_t n, bool write) const;
  const HostMemoryTiming& timing() const { return timing_; }
  const HostMemoryStats& stats() const { return stats_; }

  // The bytes committed so far (every byte ever written is inside; the rest read as 0).
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  void checkRange(std::uint32_t off, std::uint32_t n, const char* what) const;
  void grow(std::uint64_t need);

  std::uint32_t capacity_;
  HostMemoryTiming timing_;
  std::uint32_t width_shift_ = 3;
  std::vector<std::uint8_t> bytes_;
  HostMemoryStats stats_;
};

}  // namespace gleanmer::cache
