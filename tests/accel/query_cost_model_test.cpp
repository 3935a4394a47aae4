// The query engines' cost models (models/accel/query_cost_model.h): the R-tree engine's box-test
// lanes, pick step and volume unit, and the regression unit's load, gate and evaluation stages.
// Each formula is checked against a hand computation with distinct parameter values, so a term
// that is dropped, doubled or weighted by the wrong parameter fails.
#include "gleanmer/accel/query_cost_model.h"

#include <gtest/gtest.h>

#include "gleanmer/config/config.h"

using namespace gleanmer;
using namespace gleanmer::accel;

namespace {

RtreeCostParams rtreeParams(std::uint32_t lanes) {
  return RtreeCostParams{.box_test_lanes = lanes,
                         .box_test_latency_cycles = 2,
                         .pick_cycles = 3,
                         .volume_pipelined = false,
                         .volume_eval_latency_cycles = 5,
                         .node_write_cycles = 7,
                         .result_cycles = 11};
}

// One search visit of a full node (the fan-out, 8 entries).
gmmap::RTreeCounters oneFullVisit() {
  gmmap::RTreeCounters t;
  t.searches = 1;
  t.search_node_visits = 1;
  t.search_entry_tests = 8;
  t.search_visits_8_entries = 1;
  return t;
}

RegressionCostParams regressionParams(bool pipelined) {
  return RegressionCostParams{.units = 1,
                              .pipelined = pipelined,
                              .evaluation_latency_cycles = 40,
                              .gating_test_cycles = 1,
                              .register_load_bytes = 8,
                              .batch_overhead_cycles = 4,
                              .coordinate_cycles = 2,
                              .gaussian_record_bytes = 37};
}

// One batch of 16 coordinates: 5 Gaussians, each gated against every coordinate, 30 pass.
gmmap::QueryCounters batchOf16() {
  return gmmap::QueryCounters{.coordinates = 16,
                              .batches = 1,
                              .gaussians_fetched = 5,
                              .gating_tests = 80,
                              .evaluations = 30,
                              .occupied_evaluations = 20};
}

}  // namespace

TEST(RtreeCost, ANodeVisitIsItsEntriesOverTheLanesPlusLatencyAndPick) {
  // 8 entries: ceil(8 / lanes) test cycles + latency 2 + pick 3.
  EXPECT_EQ(rtreeCycles(rtreeParams(8), oneFullVisit()), 1u + 2u + 3u);
  EXPECT_EQ(rtreeCycles(rtreeParams(4), oneFullVisit()), 2u + 2u + 3u);
  EXPECT_EQ(rtreeCycles(rtreeParams(2), oneFullVisit()), 4u + 2u + 3u);
  EXPECT_EQ(rtreeCycles(rtreeParams(1), oneFullVisit()), 8u + 2u + 3u);
  // Halving the lanes from 4 to 2 adds ceil(8/2) - ceil(8/4) = 2 cycles per full-node visit.
  EXPECT_EQ(rtreeCycles(rtreeParams(2), oneFullVisit()) - rtreeCycles(rtreeParams(4), oneFullVisit()),
            2u);
}

TEST(RtreeCost, TheLanesRoundUpPerVisitNotOverTheSearch) {
  // Two visits of 3 entries on 2 lanes: 2 + 2 test cycles (not ceil(6 / 2) = 3).
  gmmap::RTreeCounters t;
  t.search_node_visits = 2;
  t.search_entry_tests = 6;
  t.search_visits_3_entries = 2;
  EXPECT_EQ(rtreeCycles(rtreeParams(2), t), 2u * (2u + 2u + 3u));
  // A visit of an empty root tests nothing but still waits for the pick.
  gmmap::RTreeCounters empty;
  empty.search_node_visits = 1;
  EXPECT_EQ(rtreeCycles(rtreeParams(2), empty), 2u + 3u);
  EXPECT_EQ(rtreeVisitCycles(rtreeParams(3), 7), 3u + 2u + 3u);
}

TEST(RtreeCost, InsertionsAndRemovalsChargeTheVolumeUnitPickAndLanes) {
  gmmap::RTreeCounters t;
  t.search_results = 13;
  t.insert_node_visits = 2;
  t.pick_branch_evals = 4;
  t.split_volume_evals = 6;
  t.remove_node_visits = 3;
  t.remove_entry_tests = 9;
  t.node_writes = 17;
  t.inserts = 1;  // one insertion: 2 visits, a branch picked at the first
  // Iterative volume unit: II = latency 5, nothing left to drain.
  const std::uint64_t insert = 2u * 3u + (4u + 6u) * 5u;
  const std::uint64_t remove = 3u * (2u + 3u) + 3u;  // ceil(9 / 4) = 3 on 4 lanes
  EXPECT_EQ(rtreeCycles(rtreeParams(4), t), insert + remove + 17u * 7u + 13u * 11u);
  // A longer latency of the iterative unit scales the volume evaluations only.
  RtreeCostParams slow = rtreeParams(4);
  slow.volume_eval_latency_cycles = 20;
  EXPECT_EQ(rtreeCycles(slow, t) - rtreeCycles(rtreeParams(4), t), (4u + 6u) * 15u);
  // Pipelined: an evaluation per cycle and the latency drained once per branch picked.
  RtreeCostParams pipelined = slow;
  pipelined.volume_pipelined = true;
  EXPECT_EQ(rtreeCycles(pipelined, t),
            2u * 3u + (4u + 6u) * 1u + 1u * 19u + remove + 17u * 7u + 13u * 11u);
}

TEST(RegressionCost, AnIterativeUnitAcceptsAPairPerLatency) {
  // Iterative: II = latency 40; the 30 evaluations dominate load (5 x ceil(37/8) = 25) and
  // gate (80). Overhead 4, 16 x 2 finalisation, fill 5, stream 30 x 40, no drain.
  EXPECT_EQ(regressionCycles(regressionParams(false), batchOf16()), 4u + 32u + 5u + 1200u);
  // A longer latency shows one for one per evaluation.
  RegressionCostParams slower = regressionParams(false);
  slower.evaluation_latency_cycles = 41;
  EXPECT_EQ(regressionCycles(slower, batchOf16()) -
                regressionCycles(regressionParams(false), batchOf16()),
            30u);
  // Two units (each with its gate) halve the evaluation stream.
  RegressionCostParams two = regressionParams(false);
  two.units = 2;
  EXPECT_EQ(regressionCycles(two, batchOf16()), 4u + 32u + 5u + 15u * 40u);
}

TEST(RegressionCost, APipelinedUnitIsGateBoundAndDrainsItsLatencyOncePerBatch) {
  // Pipelined: II 1; the gate (80 pairs) is the slowest stage; the last evaluation drains 39.
  EXPECT_EQ(regressionCycles(regressionParams(true), batchOf16()), 4u + 32u + 5u + 80u + 39u);
  // A narrower register load makes the load stage the slowest: 5 x ceil(37/2) = 95.
  RegressionCostParams narrow = regressionParams(true);
  narrow.register_load_bytes = 2;
  EXPECT_EQ(regressionCycles(narrow, batchOf16()), 4u + 32u + 19u + 95u + 39u);
  // A serial gate (6 cycles per pair) makes it 480.
  RegressionCostParams serial_gate = regressionParams(true);
  serial_gate.gating_test_cycles = 6;
  EXPECT_EQ(regressionCycles(serial_gate, batchOf16()), 4u + 32u + 5u + 480u + 39u);
}

TEST(RegressionCost, ABatchWithoutGaussiansCostsItsOverheadAndCoordinates) {
  gmmap::QueryCounters q{.coordinates = 3, .batches = 1};
  EXPECT_EQ(regressionCycles(regressionParams(true), q), 4u + 6u);
  EXPECT_EQ(regressionCycles(regressionParams(true), {}), 0u);
}

TEST(QueryCostKeys, OutOfRangeValuesAreRefusedAndDefaultsArePlausible) {
  // Registering the keys checks every default against its plausible range.
  config::ParamRegistry r;
  ASSERT_NO_THROW(r.add(config::specsOf(RtreeCostParams::fields(), RtreeCostParams{},
                                        "accel.rtree.")));
  ASSERT_NO_THROW(r.add(config::specsOf(RegressionCostParams::fields(), RegressionCostParams{},
                                        "accel.regression.")));
  for (const char* key : {"accel.rtree.box_test_lanes", "accel.rtree.box_test_latency_cycles",
                          "accel.rtree.volume_eval_latency_cycles", "accel.regression.units",
                          "accel.regression.evaluation_latency_cycles",
                          "accel.regression.register_load_bytes"}) {
    const config::ParamSpec* s = r.find(key);
    ASSERT_NE(s, nullptr) << key;
    EXPECT_TRUE(s->hasPlausibleRange()) << key;
    EXPECT_EQ(s->description.find("first cut"), std::string::npos) << key;
  }
  config::Config c(r);
  EXPECT_ANY_THROW(c.set("accel.rtree.box_test_lanes=0"));
  EXPECT_ANY_THROW(c.set("accel.rtree.box_test_lanes=9"));  // more lanes than a node has entries
  EXPECT_ANY_THROW(c.set("accel.regression.units=0"));
  EXPECT_ANY_THROW(c.set("accel.regression.register_load_bytes=0"));
  EXPECT_ANY_THROW(c.set("accel.regression.gating_test_cycles=0"));
  EXPECT_NO_THROW(c.set("accel.regression.pipelined=true"));
  EXPECT_NO_THROW(c.set("accel.rtree.box_test_lanes=4"));
}
