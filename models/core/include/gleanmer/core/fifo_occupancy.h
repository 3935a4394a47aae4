#pragma once
// Occupancy statistics of a bounded FIFO, kernel-free (the SystemC StreamFifo feeds it with the
// cycle of every level change). Time is counted in cycles of the FIFO's Clock.
//   - pushes, pops, maximum level;
//   - the time integral of the level (level x cycles), hence the average occupancy;
//   - cycles spent full and cycles spent empty.
#include <cstddef>
#include <cstdint>

namespace gleanmer::bus {

class FifoOccupancy {
 public:
  explicit FifoOccupancy(std::size_t capacity);

  std::size_t capacity() const { return capacity_; }
  std::size_t level() const { return level_; }
  std::size_t maxLevel() const { return max_level_; }
  std::uint64_t pushes() const { return pushes_; }
  std::uint64_t pops() const { return pops_; }

  // One entry in / out at `cycle` (cycles never decrease; a smaller one is treated as equal to
  // the last). push() beyond the capacity or pop() when empty throws std::logic_error.
  void push(std::uint64_t cycle);
  void pop(std::uint64_t cycle);
  // Drops every entry (reset) at `cycle`.
  void clear(std::uint64_t cycle);

  // Statistics up to `now` (>= the last change).
  std::uint64_t levelCycles(std::uint64_t now) const;  // sum of level over cycles
  std::uint64_t fullCycles(std::uint64_t now) const;
  std::uint64_t emptyCycles(std::uint64_t now) const;
  double averageLevel(std::uint64_t now) const;  // levelCycles / now (0 at cycle 0)

 private:
  void advance(std::uint64_t cycle);

  std::size_t capacity_;
  std::size_t level_ = 0;
  std::size_t max_level_ = 0;
  std::uint64_t pushes_ = 0;
  std::uint64_t pops_ = 0;
  std::uint64_t last_ = 0;  // cycle of the last change
  std::uint64_t level_cycles_ = 0;
  std::uint64_t full_cycles_ = 0;
  std::uint64_t empty_cycles_ = 0;
};

}  // namespace gleanmer::bus
