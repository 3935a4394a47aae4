#include "gleanmer/accel/regression_engine.h"

namespace gleanmer::accel {

using bus::RegisterAccess;

RegressionEngine::RegressionEngine(sc_core::sc_module_name name, const bus::Clock& clock,
                                   AccelRegisterBlock* regs, const RegressionEngineConfig& config,
                                   io::QueryFifo& input, io::ResultFifo& output,
                                   GmJobFifo& map_jobs)
    : Engine(name, clock, regs, GLEANMER_ACCEL_PAGE_REGRESSION),
      config_(config),
      input_(input),
      output_(output),
      map_jobs_(map_jobs),
      answered_(std::string(this->name()) + ".answered", clock,
                config.pipeline_batches == 0 ? 1 : config.pipeline_batches) {
  batch_ = config_.batch;
  setFifoProbes([this] { return input_.size(); }, [this] { return output_.size(); });
  addRegister(GLEANMER_REGRESSION_BATCH,
              bus::RegisterDevice::Register{
                  "BATCH", RegisterAccess::kReadWrite, [this] { return batch_; },
                  [this](std::uint32_t v) { return setBatchSize(v); }, nullptr, bus::kWidth4});
  addRegister(
      GLEANMER_REGRESSION_COUNT,
      bus::RegisterDevice::Register{"COUNT", RegisterAccess::kReadWrite, [this] { return count_; },
                                    [this](std::uint32_t v) {
                                      if (running_) return false;
                                      count_ = v;
                                      return true;
                                    },
                                    nullptr, bus::kWidth4});
  addCounter(GLEANMER_REGRESSION_DONE, "DONE", [this] { return done_; });
  addCounter(GLEANMER_REGRESSION_BATCHES, "BATCHES", [this] { return phase_.counters.batches; });
  addCounter(GLEANMER_REGRESSION_EVALS, "EVALS", [this] { return phase_.counters.evaluations; });
  addCounter(GLEANMER_REGRESSION_CYCLES, "CYCLES",
             [this] { return phase_.end_cycle - phase_.start_cycle; });
  SC_THREAD(issue);
  SC_THREAD(evaluate);
}

bool RegressionEngine::setBatchSize(std::uint32_t b) {
  if (running_ || b < 1 || b > GLEANMER_REGRESSION_MAX_BATCH) return false;
  batch_ = b;
  return true;
}

void RegressionEngine::reset() {
  batch_ = config_.batch;
  count_ = 0;
  done_ = issued_ = 0;
  phase_ = QueryPhaseRecord{};
  answered_.clear();
}

void RegressionEngine::start() {
  running_ = true;
  failed_ = false;
  issued_ = done_ = 0;
  phase_ = QueryPhaseRecord{};
  phase_.start_cycle = clock().now();
  pending_ = io::ResultBatch{};
  start_event_.notify(sc_core::SC_ZERO_TIME);
}

void RegressionEngine::issue() {
  // The batch address generator; the engine's residency is its evaluation datapath's.
  for (;;) {
    while (!running_ || issued_ >= count_ || failed_)
      wait(start_event_);
    io::QueryBatch host = input_.pop();
    syncToEdge();
    const std::size_t n = host.coordinates.size();
    for (std::size_t i = 0; i < n; i += batch_) {
      const std::size_t m = std::min<std::size_t>(batch_, n - i);
      auto job = std::make_shared<GmJob>();
      job->kind = GmJob::Kind::kQuery;
      job->id = host.index;
      job->coordinates.reserve(m);
      for (std::size_t j = 0; j < m; ++j) {
        const io::QueryCoordinate& q = host.coordinates[i + j];
        job->coordinates.push_back(gmmap::Vec3{q[0], q[1], q[2]});
      }
      // The last regression batch of a host batch closes its result batch.
      job->last_of_host_batch = i + m == n;
      // Runs in the Gaussian management engine's thread: hands the answered batch on (waits
      // while the evaluation is behind: back-pressure on the R-tree engine).
      job->done = [this](const GmJobPtr& j) { answered_.push(j); };
      map_jobs_.push(job);
    }
    issued_ += n;
  }
}

void RegressionEngine::evaluate() {
  for (;;) {
    enter(running_ ? EngineState::kStallIn : EngineState::kIdle);
    GmJobPtr job = answered_.pop();
    syncToEdge();
    if (job->error != 0) {
      if (!failed_) {
        failed_ = true;
        running_ = false;
        phase_.error = job->error;
        phase_.end_cycle = clock().now();
        reportError(job->error, job->error == GLEANMER_ACCEL_ERR_BUS ? job->error_info : job->id,
                    job->error == GLEANMER_ACCEL_ERR_BUS ? GLEANMER_ACCEL_PAGE_GMGMT : page());
      }
      continue;
    }
    const std::uint64_t cycles = regressionCycles(config_.cost, job->query);
    work(cycles);
    phase_.evaluation_cycles += cycles;
    phase_.counters += job->query;
    phase_.rtree += job->query_rtree;
    totals_ += job->query;
    rtree_totals_ += job->query_rtree;
    pending_.index = job->id;
    for (const gmmap::Occupancy& o : job->answers) {
      pending_.occupancy.push_back(o.occupancy);
      pending_.variance.push_back(o.variance);
    }
    if (job->last_of_host_batch) {
      const std::size_t n = pending_.occupancy.size();
      enter(EngineState::kStallOut);
      output_.push(std::move(pending_));
      pending_ = io::ResultBatch{};
      done_ += n;
      phase_.coordinates = done_;
      if (running_ && done_ >= count_) {
        running_ = false;
        phase_.end_cycle = clock().now();
        countFrame();
        reportFrameDone(0);
      }
    }
  }
}

}  // namespace gleanmer::accel
