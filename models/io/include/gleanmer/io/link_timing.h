#pragma once
// LinkTiming: the host link's bandwidth in cycles of the IO clock, kernel-free. A link of B bytes
// per second in a clock of F Hz moves B / F bytes per cycle; transfers are serialised, and the
// arithmetic is exact (integer, in units of 1/B of a cycle), so many small transfers never drift
// from one big one: the arrival cycle of the last byte is ceil(total link time).
#include <cstdint>

namespace gleanmer::io {

class LinkTiming {
 public:
  // Both rates are rounded to whole numbers; throws std::invalid_argument if either is < 1.
  LinkTiming(double bytes_per_second, double clock_hz);

  // Moves `bytes`, starting no earlier than `ready_cycle` and after the previous transfer;
  // returns the first cycle at which all of them have arrived.
  std::uint64_t transfer(std::uint64_t ready_cycle, std::uint64_t bytes);
  // Cycles `bytes` take on an idle link (rounded up).
  std::uint64_t cyclesFor(std::uint64_t bytes) const;

  std::uint64_t bytes() const { return bytes_; }
  std::uint64_t transfers() const { return transfers_; }
  // Cycles the link was busy (sum of transfer times, rounded up once at the end).
  std::uint64_t busyCycles() const;
  // Cycle at which the link is free again (rounded up).
  std::uint64_t busyUntil() const;

 private:
  __extension__ typedef unsigned __int128 Units;  // 1 cycle = bytes_per_second_ units
  std::uint64_t bytes_per_second_;
  std::uint64_t clock_hz_;
  Units until_ = 0;
  Units busy_ = 0;
  std::uint64_t bytes_ = 0;
  std::uint64_t transfers_ = 0;
};

}  // namespace gleanmer::io
