#include "gleanmer/accel/query_cost_model.h"

#include <algorithm>

namespace gleanmer::accel {

using gmmap::Count;

namespace {

std::uint64_t ceilDiv(std::uint64_t a, std::uint64_t b) {
  return b == 0 ? a : (a + b - 1) / b;
}

}  // namespace

std::uint64_t rtreeVisitCycles(const RtreeCostParams& p, std::uint64_t entries) {
  return ceilDiv(entries, p.box_test_lanes) + p.box_test_latency_cycles + p.pick_cycles;
}

std::uint64_t rtreeCycles(const RtreeCostParams& p, const gmmap::RTreeCounters& t) {
  // Searches: each visit tests its node's entries on the lanes; an empty root is a visit that
  // tests nothing.
  std::uint64_t search = 0;
  Count with_entries = 0;
  for (int e = 1; e <= gmmap::RTreeCounters::kMaxVisitEntries; ++e) {
    const Count n = t.*gmmap::RTreeCounters::searchVisitsWith(e);
    search += n * rtreeVisitCycles(p, static_cast<std::uint64_t>(e));
    with_entries += n;
  }
  search += (t.search_node_visits - std::min(with_entries, t.search_node_visits)) *
            rtreeVisitCycles(p, 0);
  // Removals test a node's entries until the one on the path is found (the counters give the
  // total, not per visit: the lanes' rounding is taken over the whole job).
  const std::uint64_t remove = t.remove_node_visits * rtreeVisitCycles(p, 0) +
                               ceilDiv(t.remove_entry_tests, p.box_test_lanes);
  // Insertions: the descent picks a branch per level above the target one (every visit but the
  // last of each insertion) from the volume unit's evaluations, and waits for the last of them.
  const std::uint64_t ii = p.volumeIi();
  const Count final_visits = t.inserts + t.reinserted_entries;
  const Count picks = t.insert_node_visits - std::min(final_visits, t.insert_node_visits);
  const std::uint64_t insert = t.insert_node_visits * p.pick_cycles +
                               (t.pick_branch_evals + t.split_volume_evals) * ii +
                               picks * (p.volume_eval_latency_cycles - ii);
  return search + remove + insert + t.node_writes * p.node_write_cycles +
         t.search_results * p.result_cycles;
}

std::uint64_t RegressionCostParams::gaussianLoadCycles() const {
  return ceilDiv(gaussian_record_bytes, register_load_bytes);
}

std::uint64_t regressionCycles(const RegressionCostParams& p, const gmmap::QueryCounters& q) {
  if (q.coordinates == 0) return 0;
  const std::uint64_t load = p.gaussianLoadCycles();
  const std::uint64_t ii = p.evaluationIi();
  const std::uint64_t units = std::max<std::uint64_t>(p.units, 1);
  // The three stages of the stream (each unit has its gate); the Gaussian registers are
  // double-buffered, so the next record loads while the current one is gated and evaluated.
  const std::uint64_t loading = q.gaussians_fetched * load;
  const std::uint64_t gating = ceilDiv(q.gating_tests, units) * p.gating_test_cycles;
  const std::uint64_t evaluating = ceilDiv(q.evaluations, units) * ii;
  const std::uint64_t stream = std::max({loading, gating, evaluating});
  // Fill (the first record) and drain (the last evaluation's remaining latency).
  const std::uint64_t fill = q.gaussians_fetched > 0 ? load : 0;
  const std::uint64_t drain = q.evaluations > 0 ? p.evaluation_latency_cycles - ii : 0;
  return q.batches * p.batch_overhead_cycles + q.coordinates * p.coordinate_cycles + fill +
         stream + drain;
}

const config::Fields<RtreeCostParams>& RtreeCostParams::fields() {
  using P = RtreeCostParams;
  static const config::Fields<P> f = {
      config::number<P>("box_test_lanes", &P::box_test_lanes, "entries/cycle", 1, 8,
                        "entry-box overlap tests per cycle (6 compares each); a node visit tests "
                        "its entries in ceil(entries / lanes) cycles")
          .plausible(1, 8,
                     "from one lane (a serial compare of the entries as they stream in) to the "
                     "node fan-out (every entry of a node at once)"),
      config::number<P>("box_test_latency_cycles", &P::box_test_latency_cycles, "cycles", 0, 64,
                        "per node visit: latency of the box-test pipeline (compares and the "
                        "AND of their results) before the children are known")
          .plausible(1, 4,
                     "six fp32 compares in parallel and a 6-input AND: one or two stages at "
                     "250 MHz in 16 nm, up to four with registered inputs and outputs"),
      config::number<P>("pick_cycles", &P::pick_cycles, "cycles", 0, 64,
                        "per node visit: count/level decode and the choice of the next child "
                        "(its address goes to the cache)")
          .plausible(1, 4, "a priority encoder over the lanes' results and an address add"),
      config::flag<P>("volume_pipelined", &P::volume_pipelined,
                      "sphere-volume unit (PickBranch, PickSeeds, ChoosePartition): true, one "
                      "unit per operation, an evaluation accepted per cycle; false, one unit per "
                      "operation type, II = its latency. Both are plausible"),
      config::number<P>("volume_eval_latency_cycles", &P::volume_eval_latency_cycles, "cycles", 1,
                        1000,
                        "latency of one volume evaluation: union box, diagonal (3 sub, 3 mult, 2 "
                        "add, sqrt), cube, x unit-sphere volume, growth")
          .plausible(8, 60,
                     "about 12 dependent fp32 operations of 1-4 cycles and a square root of "
                     "4-20 cycles at 250 MHz in 16 nm"),
      config::number<P>("node_write_cycles", &P::node_write_cycles, "cycles", 0, 64,
                        "per node record written: count/level encode and record assembly")
          .plausible(1, 4, "a register copy and an encode, one or a few cycles"),
      config::number<P>("result_cycles", &P::result_cycles, "cycles", 0, 64,
                        "per search result handed to the requester")
          .plausible(1, 2, "one handle per cycle on the result port"),
  };
  return f;
}

const config::Fields<RegressionCostParams>& RegressionCostParams::fields() {
  using P = RegressionCostParams;
  static const config::Fields<P> f = {
      config::number<P>("units", &P::units, "units", 1, 64,
                        "evaluation units of the regression datapath; a batch's passing "
                        "(Gaussian, coordinate) pairs are spread over them")
          .plausible(1, 16,
                     "one datapath (a low-power query core) up to one per coordinate of a "
                     "batch of 16"),
      config::flag<P>("pipelined", &P::pipelined,
                      "true: one unit per operation of the evaluation, a pair accepted per cycle "
                      "(II 1); false: one unit per operation type shared by the steps, the next "
                      "pair accepted when the previous is done (II = evaluation latency). Both "
                      "are plausible"),
      config::number<P>("evaluation_latency_cycles", &P::evaluation_latency_cycles, "cycles", 1,
                        1000,
                        "latency of one (Gaussian, coordinate) evaluation: d = x - mu, forward "
                        "substitution, squared norm, exp, weight and accumulation")
          .plausible(16, 120,
                     "20-30 dependent fp operations (exp as a degree-4 polynomial) of 1-4 "
                     "cycles each at 250 MHz in 16 nm"),
      config::number<P>("gating_test_cycles", &P::gating_test_cycles, "cycles", 1, 64,
                        "per (Gaussian, coordinate) pair: the 2-sigma box containment test")
          .plausible(1, 6, "six compares in parallel (1) up to one shared comparator (6)"),
      config::number<P>("register_load_bytes", &P::register_load_bytes, "bytes/cycle", 1, 256,
                        "width of the Gaussian register load: a record takes ceil(record bytes "
                        "/ width) cycles")
          .plausible(4, 64,
                     "one 32-bit word up to a whole cache line (64 B) per cycle; 8 B is the "
                     "64-bit register write port"),
      config::number<P>("batch_overhead_cycles", &P::batch_overhead_cycles, "cycles", 0, 1e6,
                        "per batch: batch box, search start and result hand-off")
          .plausible(2, 16, "a few control states of the batch sequencer"),
      config::number<P>("coordinate_cycles", &P::coordinate_cycles, "cycles", 0, 1e6,
                        "per coordinate: occupancy and variance from its sums (one division, "
                        "pipelined)")
          .plausible(1, 24,
                     "a pipelined divider (1) up to an iterative divide and the three "
                     "multiplies in sequence"),
  };
  return f;
}

}  // namespace gleanmer::accel
