#include "gleanmer/core/fifo_occupancy.h"

#include <stdexcept>

namespace gleanmer::bus {

FifoOccupancy::FifoOccupancy(std::size_t capacity) : capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("FIFO capacity must be at least 1");
}

void FifoOccupancy::advance(std::uint64_t cycle) {
  if (cycle <= last_) return;
  const std::uint64_t dt = cycle - last_;
  level_cycles_ += dt * level_;
  if (level_ == capacity_) full_cycles_ += dt;
  if (level_ == 0) empty_cycles_ += dt;
  last_ = cycle;
}

void FifoOccupancy::push(std::uint64_t cycle) {
  if (level_ >= capacity_) throw std::logic_error("FIFO push beyond its capacity");
  advance(cycle);
  level_++;
  pushes_++;
  if (level_ > max_level_) max_level_ = level_;
}

void FifoOccupancy::pop(std::uint64_t cycle) {
  if (level_ == 0) throw std::logic_error("FIFO pop when empty");
  advance(cycle);
  level_--;
  pops_++;
}

void FifoOccupancy::clear(std::uint64_t cycle) {
  advance(cycle);
  level_ = 0;
}

std::uint64_t FifoOccupancy::levelCycles(std::uint64_t now) const {
  return level_cycles_ + (now > last_ ? (now - last_) * level_ : 0);
}

std::uint64_t FifoOccupancy::fullCycles(std::uint64_t now) const {
  return full_cycles_ + (now > last_ && level_ == capacity_ ? now - last_ : 0);
}

std::uint64_t FifoOccupancy::emptyCycles(std::uint64_t now) const {
  return empty_cycles_ + (now > last_ && level_ == 0 ? now - last_ : 0);
}

double FifoOccupancy::averageLevel(std::uint64_t now) const {
  return now == 0 ? 0.0 : static_cast<double>(levelCycles(now)) / static_cast<double>(now);
}

}  // namespace gleanmer::bus
