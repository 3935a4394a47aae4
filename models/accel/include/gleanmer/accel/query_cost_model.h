#pragma once
// The query engines' cost models, kernel-free: the R-tree engine's cycles for the tree work of a
// construction step or a query batch, and the regression unit's cycles for one batch, from the
// golden model's counters (gleanmer/gmmap/counters.h) and a structural description: how many
// lanes or units, their initiation interval (II) and latency. The same keys set the area
// (power/tables/area.json names them as copy and unit counts). The node and Gaussian records'
// memory transfers are not in here: the Gaussian cache charges them.
// docs/accelerator.md ("Query") gives the formulas, docs/microarchitecture.md the structure.
#include <cstdint>

#include "gleanmer/config/fields.h"
#include "gleanmer/gmmap/counters.h"

namespace gleanmer::accel {

// R-tree engine (Gaussian management): a node visit tests the node's entries `box_test_lanes`
// at a time on box-test lanes (6 compares each) whose result takes `box_test_latency_cycles`,
// then the pick/compare step chooses the children to follow (`pick_cycles`); the next visit
// depends on it, so visits do not overlap. Insertions evaluate sphere volumes (PickBranch,
// PickSeeds, ChoosePartition) on one volume unit: pipelined (one evaluation per cycle, its
// latency drained once per branch picked) or iterative (one unit per operation type, II = its
// latency).
struct RtreeCostParams {
  std::uint32_t box_test_lanes = 2;            // entries of a node tested per cycle
  std::uint64_t box_test_latency_cycles = 2;   // compare + AND-reduce of the overlap result
  std::uint64_t pick_cycles = 1;               // next child / count-level decode per visit
  bool volume_pipelined = true;                // volume unit: II 1 (true) or II = latency
  std::uint64_t volume_eval_latency_cycles = 24;  // union, diagonal, sqrt, cube, growth
  std::uint64_t node_write_cycles = 1;         // node record assembly
  std::uint64_t result_cycles = 1;             // one search result handed on per cycle

  std::uint64_t volumeIi() const { return volume_pipelined ? 1 : volume_eval_latency_cycles; }
  static const config::Fields<RtreeCostParams>& fields();
};
// Cycles of one search visit of a node of `entries` entries.
std::uint64_t rtreeVisitCycles(const RtreeCostParams& p, std::uint64_t entries);
std::uint64_t rtreeCycles(const RtreeCostParams& p, const gmmap::RTreeCounters& t);

// Regression unit: each Gaussian of the batch's search is loaded into the unit's (double-
// buffered) Gaussian registers, `register_load_bytes` per cycle, gated against every coordinate
// of the batch (`gating_test_cycles` per (Gaussian, coordinate) pair) and evaluated for the
// pairs that pass, time-interleaved over the batch's coordinates on `units` evaluation units
// (each with its gate).
// A pipelined unit accepts a pair per cycle (II 1) and drains its latency once per batch; an
// iterative unit (one arithmetic unit per operation type, shared by the steps) accepts the next
// pair when the previous one is done (II = latency). Load, gate and evaluation are stages of one
// stream: the slowest sets the batch's rate. Per batch, an overhead (batch box, search start);
// per coordinate, the final division.
struct RegressionCostParams {
  std::uint32_t units = 1;                         // evaluation units
  bool pipelined = false;                          // II 1 (true) or II = latency (false)
  std::uint64_t evaluation_latency_cycles = 48;    // Mahalanobis + exp + accumulate
  std::uint64_t gating_test_cycles = 1;            // 6 compares in parallel
  std::uint32_t register_load_bytes = 8;           // Gaussian register load width
  std::uint64_t batch_overhead_cycles = 4;         // batch box, search start
  std::uint64_t coordinate_cycles = 1;             // per coordinate: final division (pipelined)
  // Not a key: the packed Gaussian record (gmmap::gaussianRecordBytes of the number format),
  // set by the accelerator from accel.number_format.
  std::uint32_t gaussian_record_bytes = 37;

  std::uint64_t evaluationIi() const { return pipelined ? 1 : evaluation_latency_cycles; }
  std::uint64_t gaussianLoadCycles() const;
  static const config::Fields<RegressionCostParams>& fields();
};
// Cycles of one regression batch (q.batches == 1; a sum of batches is charged as one stream
// with each batch's overhead).
std::uint64_t regressionCycles(const RegressionCostParams& p, const gmmap::QueryCounters& q);

}  // namespace gleanmer::accel
