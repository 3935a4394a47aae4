#pragma once
// The ISS core's view of the bus (kernel-free). The SystemC shell (CpuCore) implements it with
// TLM-2.0 transactions; kernel-free tests use FlatMemory. Addresses are 32-bit physical.

#include <cstddef>
#include <cstdint>

namespace gleanmer::cpu {

enum class AccessType : std::uint8_t { kFetch, kLoad, kStore };

struct BusResult {
  bool ok = true;                    // false: bus error (DECERR/SLVERR) -> access-fault trap
  std::uint32_t latency_cycles = 0;  // CPU cycles the access took beyond the instruction's cost
  std::uint32_t wait_cycles = 0;     // part of latency_cycles spent waiting for other masters
};

class MemoryInterface {
 public:
  virtual ~MemoryInterface() = default;
  // Reads `size` (1, 2 or 4) little-endian bytes at `addr` into the low bits of `value`.
  // `cycle` is the CPU cycle at which the access is issued. The CPU never overlaps its own
  // accesses: a data access is issued after the instruction's fetch (if it missed the decode
  // cache) has completed. Fetches are aligned 4-byte reads.
  virtual BusResult read(std::uint32_t addr, unsigned size, std::uint32_t& value, AccessType type,
                         std::uint64_t cycle) = 0;
  virtual BusResult write(std::uint32_t addr, unsigned size, std::uint32_t value,
                          std::uint64_t cycle) = 0;
  // A word-aligned access of some byte lanes only (`lanes`: bit i selects byte word_addr +
  // i; 1..15), with the bytes in their lanes of `value` (AXI WSTRB / TLM byte enables). The hart
  // issues it for a piece of a split misaligned access (CpuConfig::misaligned = split) whose bytes
  // in one word are not a naturally aligned 1- or 2-byte access (e.g. bytes 1..3); the other pieces
  // use read()/write(). The default is a bus error (a target without byte enables).
  virtual BusResult readLanes(std::uint32_t word_addr, unsigned lanes, std::uint32_t& value,
                              std::uint64_t cycle);
  virtual BusResult writeLanes(std::uint32_t word_addr, unsigned lanes, std::uint32_t value,
                               std::uint64_t cycle);
  // Side-effect-free accesses for a debugger (no time, no device side effects where possible).
  // Return the number of bytes transferred (0 on error).
  virtual std::size_t debugRead(std::uint32_t addr, std::uint8_t* data, std::size_t len) = 0;
  virtual std::size_t debugWrite(std::uint32_t addr, const std::uint8_t* data, std::size_t len) = 0;
};

inline BusResult MemoryInterface::readLanes(std::uint32_t /*word_addr*/, unsigned /*lanes*/,
                                            std::uint32_t& value, std::uint64_t /*cycle*/) {
  value = 0;
  return BusResult{false, 0};
}
inline BusResult MemoryInterface::writeLanes(std::uint32_t /*word_addr*/, unsigned /*lanes*/,
                                             std::uint32_t /*value*/, std::uint64_t /*cycle*/) {
  return BusResult{false, 0};
}

// A memory window the core may access directly through a host pointer (TLM DMI). Latencies are
// in CPU cycles and must equal what the same access costs through MemoryInterface.
struct DmiRegion {
  std::uint32_t base = 0;
  std::uint64_t size = 0;        // bytes; base + size <= 2^32
  std::uint8_t* host = nullptr;  // host address of `base`
  std::uint32_t read_latency_cycles = 0;
  std::uint32_t write_latency_cycles = 0;
  bool readable = true;
  bool writable = true;
};

}  // namespace gleanmer::cpu
