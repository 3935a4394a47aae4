#include "gleanmer/core/clock.h"

#include <gtest/gtest.h>

using gleanmer::bus::Clock;
using sc_core::SC_NS;
using sc_core::sc_time;

TEST(Clock, PeriodsOfThePaperCorners) {
  Clock construction("construction", 125e6);
  Clock query("query", 250e6);
  EXPECT_EQ(construction.period(), sc_time(8, SC_NS));
  EXPECT_EQ(query.period(), sc_time(4, SC_NS));
  EXPECT_EQ(construction.cycles(1000), sc_time(8000, SC_NS));
  EXPECT_EQ(construction.cyclesIn(sc_time(8001, SC_NS)), 1000u);
}

TEST(Clock, EdgeAlignment) {
  Clock c("c", 125e6);
  EXPECT_EQ(c.untilEdge(sc_time(16, SC_NS)), sc_core::SC_ZERO_TIME);
  EXPECT_EQ(c.untilEdge(sc_time(17, SC_NS)), sc_time(7, SC_NS));
}

TEST(Clock, RejectsBadFrequencies) {
  EXPECT_THROW(Clock("zero", 0.0), std::invalid_argument);
  EXPECT_THROW(Clock("negative", -1.0), std::invalid_argument);
  // 3 THz has a period of 0.333 ps: not representable at 1 ps resolution.
  EXPECT_THROW(Clock("odd", 3e12), std::invalid_argument);
}

TEST(Clock, RetimingChangesPeriod) {
  Clock c("c", 125e6);
  c.setFrequencyHz(250e6);
  EXPECT_EQ(c.period(), sc_time(4, SC_NS));
}

// A frequency change during the simulation keeps the cycle count continuous and aligns the new
// edges to the time of the change (the accelerator switches between its construction and query
// corners).
TEST(Clock, RetimingDuringSimulationKeepsCyclesContinuous) {
  Clock c("c", 125e6);
  sc_core::sc_start(sc_time(84, SC_NS));  // 10.5 cycles of 8 ns
  EXPECT_EQ(c.now(), 10u);
  c.setFrequencyHz(250e6);
  EXPECT_EQ(c.now(), 10u);
  EXPECT_EQ(c.untilEdge(sc_time(84, SC_NS)), sc_core::SC_ZERO_TIME);
  EXPECT_EQ(c.untilEdge(sc_time(85, SC_NS)), sc_time(3, SC_NS));
  sc_core::sc_start(sc_time(40, SC_NS));  // 10 cycles of 4 ns
  EXPECT_EQ(c.now(), 20u);
  c.setFrequencyHz(125e6);
  sc_core::sc_start(sc_time(16, SC_NS));
  EXPECT_EQ(c.now(), 22u);
  EXPECT_EQ(c.cyclesIn(sc_time(16, SC_NS)), 2u);  // durations use the current period
}
