#pragma once
// AXI-4 burst arithmetic, in one kernel-free helper (the bugs
// users hit in AXI models are in this per-beat address and byte-lane math, so it lives once and
// is tested hard). Follows the AXI-4 specification's pseudo-code for beat addresses (A3.4.1) and
// byte lanes:
//   Aligned = floor(Start / Size) * Size
//   INCR:  beat 0 at Start, beat n > 0 at Aligned + n * Size
//   WRAP:  like INCR, but wrapping inside the Size * Length window containing Start
//   FIXED: every beat at Start
// Byte lanes are positions on a bus of `bus_width` bytes; the strobe is one bit per lane.

#include <cstdint>
#include <string>
#include <vector>

#include "gleanmer/bus/burst_type.h"

namespace gleanmer::bus {

inline constexpr std::uint64_t kAxiPageBytes = 4096;    // a burst never crosses a 4 KB boundary
inline constexpr std::uint32_t kAxiMaxBeats = 256;      // AXI-4 INCR maximum
inline constexpr std::uint32_t kAxiMaxFixedBeats = 16;  // AXI-4 FIXED maximum

struct Burst {
  std::uint64_t address = 0;     // start address (may be unaligned for INCR/FIXED)
  std::uint32_t beat_bytes = 4;  // bytes per beat (AxSIZE), a power of two <= bus width
  std::uint32_t beats = 1;       // number of beats (AxLEN + 1)
  BurstType type = BurstType::kIncr;
  // Bytes the transfer really moves; 0 = all bytes of all beats. An INCR transfer of N bytes
  // from an unaligned address ends inside its last beat: that beat's strobe is trimmed.
  std::uint64_t transfer_bytes = 0;

  bool operator==(const Burst&) const = default;
};

struct Beat {
  std::uint64_t address = 0;  // AXI address of the beat
  std::uint32_t lane = 0;     // lowest active byte lane on the bus
  std::uint32_t bytes = 0;    // active bytes in this beat (contiguous lanes)
  std::uint64_t strobe = 0;   // WSTRB: bit i = byte lane i active
};

class BurstHelper {
 public:
  // bus_width_bytes: a power of two, 1..64 (the strobe is a 64-bit mask).
  explicit BurstHelper(std::uint32_t bus_width_bytes);

  // Empty when `burst` is a legal AXI-4 burst on this bus (before splitting), else the reason.
  // INCR bursts longer than 256 beats or crossing 4 KB are legal input here: split() cuts them.
  std::string check(const Burst& burst) const;

  // Bytes moved by the whole burst.
  std::uint64_t bytes(const Burst& burst) const;

  // Address, lanes and strobe of beat `index` (0-based, < burst.beats).
  std::uint64_t beatAddress(const Burst& burst, std::uint32_t index) const;
  Beat beat(const Burst& burst, std::uint32_t index) const;

  // The lowest address of the window a WRAP burst wraps in (Size * Length aligned).
  std::uint64_t wrapBoundary(const Burst& burst) const;

  // Cuts an INCR burst into legal AXI bursts: none crosses a 4 KB boundary or exceeds 256 beats.
  // WRAP and FIXED bursts are returned unchanged (they never cross 4 KB when legal).
  std::vector<Burst> split(const Burst& burst) const;

  // The INCR burst that moves `length` bytes from `address` in beats of `beat_bytes` (0 = bus
  // width), before splitting: beats = ceil((address % beat_bytes + length) / beat_bytes).
  Burst incrFor(std::uint64_t address, std::uint64_t length, std::uint32_t beat_bytes = 0) const;

 private:
  std::uint32_t bus_width_;
};

}  // namespace gleanmer::bus
