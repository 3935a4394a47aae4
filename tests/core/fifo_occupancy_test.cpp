// FifoOccupancy (kernel-free): level integral, maximum, full and empty cycles.
#include "gleanmer/core/fifo_occupancy.h"

#include <gtest/gtest.h>

#include <stdexcept>

using gleanmer::bus::FifoOccupancy;

TEST(FifoOccupancy, IntegratesTheLevelOverCycles) {
  FifoOccupancy f(2);
  f.push(10);  // level 1 from 10
  f.push(14);  // level 2 (full) from 14
  f.pop(20);   // level 1 from 20
  f.pop(30);   // empty from 30
  EXPECT_EQ(f.pushes(), 2u);
  EXPECT_EQ(f.pops(), 2u);
  EXPECT_EQ(f.maxLevel(), 2u);
  // 4 cycles x 1 + 6 cycles x 2 + 10 cycles x 1.
  EXPECT_EQ(f.levelCycles(30), 4u + 12u + 10u);
  EXPECT_EQ(f.levelCycles(40), 26u);
  EXPECT_EQ(f.fullCycles(40), 6u);
  EXPECT_EQ(f.emptyCycles(40), 10u + 10u);
  EXPECT_DOUBLE_EQ(f.averageLevel(40), 26.0 / 40.0);
}

TEST(FifoOccupancy, OpenIntervalCountsUpToNow) {
  FifoOccupancy f(1);
  f.push(5);
  EXPECT_EQ(f.fullCycles(12), 7u);
  EXPECT_EQ(f.levelCycles(12), 7u);
  EXPECT_EQ(f.emptyCycles(12), 5u);
}

TEST(FifoOccupancy, RejectsOverflowUnderflowAndZeroCapacity) {
  EXPECT_THROW(FifoOccupancy(0), std::invalid_argument);
  FifoOccupancy f(1);
  EXPECT_THROW(f.pop(0), std::logic_error);
  f.push(0);
  EXPECT_THROW(f.push(1), std::logic_error);
  f.clear(3);
  EXPECT_EQ(f.level(), 0u);
  EXPECT_EQ(f.levelCycles(3), 3u);
}
