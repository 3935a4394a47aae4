#pragma once
// RegressionEngine: the regression unit (docs/architecture.md "Accelerator engines"; register page
// GLEANMER_ACCEL_PAGE_REGRESSION). Started by START_QUERY for COUNT coordinates: an issue thread
// takes the host's coordinate batches from the query input FIFO (io::QueryFifo), cuts them into
// regression batches of BATCH (1..64) coordinates and sends each to the Gaussian management
// engine (one R-tree search of the batch box, each overlapping Gaussian fetched once, through the
// cache); an evaluation thread takes the answered batches, charges the time-interleaved
// evaluation (query_cost_model.h regressionCycles: Gaussian register loads, gating tests and
// evaluations as one stream on the declared units, per batch and per coordinate) and, when a
// host batch is complete, pushes its occupancy results into the query output FIFO (io::ResultFifo, drained by the host link: back-pressure). The
// R-tree search of batch i + 1 overlaps the evaluation of batch i (a FIFO of `pipeline_batches`
// answered batches between them). The results are the golden Regressor's, bit for bit.
#include <cstdint>
#include <deque>
#include <systemc>

#include "gleanmer/accel/engine.h"
#include "gleanmer/accel/engine_streams.h"
#include "gleanmer/accel/query_cost_model.h"
#include "gleanmer/io/streams.h"

namespace gleanmer::accel {

struct RegressionEngineConfig {
  RegressionCostParams cost;
  std::uint32_t batch = 16;             // paper: batches of 16 coordinates (reset value)
  std::size_t pipeline_batches = 2;     // answered batches waiting for evaluation (double buffer)
};

struct QueryPhaseRecord {
  std::uint64_t coordinates = 0;
  std::uint64_t start_cycle = 0;  // accelerator clock (query corner)
  std::uint64_t end_cycle = 0;
  gmmap::QueryCounters counters;
  gmmap::RTreeCounters rtree;
  std::uint64_t evaluation_cycles = 0;
  std::uint32_t error = 0;
};

class RegressionEngine : public Engine {
 public:
  SC_HAS_PROCESS(RegressionEngine);
  RegressionEngine(sc_core::sc_module_name name, const bus::Clock& clock, AccelRegisterBlock* regs,
                   const RegressionEngineConfig& config, io::QueryFifo& input,
                   io::ResultFifo& output, GmJobFifo& map_jobs);

  // START_QUERY (the top page checks the registers first). The engine must be idle.
  void start();
  bool running() const { return running_; }
  std::uint32_t batchSize() const { return batch_; }
  std::uint32_t count() const { return count_; }
  bool setBatchSize(std::uint32_t b);
  void reset();

  const QueryPhaseRecord& phase() const { return phase_; }     // current or last
  const gmmap::QueryCounters& totals() const { return totals_; }
  const gmmap::RTreeCounters& rtreeTotals() const { return rtree_totals_; }

 private:
  void issue();
  void evaluate();

  RegressionEngineConfig config_;
  io::QueryFifo& input_;
  io::ResultFifo& output_;
  GmJobFifo& map_jobs_;
  bus::StreamFifo<GmJobPtr> answered_;
  std::uint32_t batch_ = 16;
  std::uint32_t count_ = 0;
  bool running_ = false;
  bool failed_ = false;
  sc_core::sc_event start_event_;
  std::uint64_t issued_ = 0;
  std::uint64_t done_ = 0;
  QueryPhaseRecord phase_;
  gmmap::QueryCounters totals_;
  gmmap::RTreeCounters rtree_totals_;
  io::ResultBatch pending_;
};

}  // namespace gleanmer::accel
