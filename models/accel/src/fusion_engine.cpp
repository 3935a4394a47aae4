#include "gleanmer/accel/fusion_engine.h"

namespace gleanmer::accel {

FusionEngine::FusionEngine(sc_core::sc_module_name name, const bus::Clock& clock,
                           AccelRegisterBlock* regs, const FusionEngineConfig& config,
                           FusionFifo& input, GmJobFifo& map_jobs)
    : Engine(name, clock, regs, GLEANMER_ACCEL_PAGE_FUSION),
      config_(config),
      input_(input),
      map_jobs_(map_jobs) {
  setFifoProbes([this] { return input_.size(); }, [this] { return map_jobs_.size(); });
  addCounter(GLEANMER_FUSION_LOCAL_OCC, "LOCAL_OCC",
             [this] { return last_.counters.fusion_occupied.local; });
  addCounter(GLEANMER_FUSION_LOCAL_FREE, "LOCAL_FREE",
             [this] { return last_.counters.fusion_free.local; });
  addCounter(GLEANMER_FUSION_MERGES, "MERGES",
             [this] { return totals_.fusion_free.accepted + totals_.fusion_occupied.accepted; });
  addCounter(GLEANMER_FUSION_TESTS, "TESTS", [this] {
    return totals_.hellinger.unscented_tests + totals_.hellinger.closed_form_tests;
  });
  SC_THREAD(run);
}

void FusionEngine::run() {
  for (;;) {
    enter(in_frame_ ? EngineState::kStallIn : EngineState::kIdle);
    FusionItem item = input_.pop();
    syncToEdge();
    const FrameSetup& s = *item.setup;
    if (!in_frame_) {
      if (s.kernel_epoch != epoch_) {
        slabs_.emplace(s.config.intrinsics, s.params);
        fsb_.emplace(s.params, *slabs_);
        epoch_ = s.kernel_epoch;
      }
      fsb_->begin();
      local_ = std::make_shared<gmmap::FrameGaussians>();
      frame_ = gmmap::FrameCounters{};
      in_frame_ = true;
    }
    if (item.kind == FusionItem::Kind::kEndOfFrame) {
      in_frame_ = false;
      finishFrame(item);
      continue;
    }
    for (std::size_t i = 0; i < item.occupied.size(); ++i) {
      local_->occupied.push_back(item.occupied[i]);
      fsb_->addBasis(item.bases[i]);
    }
    work(item.bases.size() * config_.basis_cycles);
  }
}

void FusionEngine::finishFrame(const FusionItem& eof) {
  // Slab free-space Gaussians (camera frame).
  gmmap::FrameCounters& c = frame_;
  fsb_->finish(local_->free, c.free_space, c.hellinger, c.gaussians);
  FusionFrameRecord rec;
  rec.frame_index = eof.frame_index;
  rec.free_space_cycles = freeSpaceCycles(config_.cost, c.free_space, c.hellinger, c.gaussians);
  rec.free_space_counters = c;
  work(rec.free_space_cycles);
  // Fusion into the map through the Gaussian management engine.
  auto job = std::make_shared<GmJob>();
  job->kind = GmJob::Kind::kFuse;
  job->id = eof.frame_index;
  job->setup = eof.setup;
  job->local = local_;
  job_returned_ = false;
  job->done = [this](const GmJobPtr&) {
    job_returned_ = true;
    job_ready_.notify(sc_core::SC_ZERO_TIME);
  };
  enter(EngineState::kStallOut);
  map_jobs_.push(job);
  while (!job_returned_)
    wait(job_ready_);
  // The R-tree engine and the memory first, then the fusion math (the two alternate in the
  // chip; their sum is the step's length).
  const sc_core::sc_time base = job->start_time;
  const sc_core::sc_time map_done = base + clock().cycles(job->rtree_cycles + job->memory_cycles);
  if (map_done > sc_core::sc_time_stamp()) wait(map_done - sc_core::sc_time_stamp());
  if (job->error == 0) work(job->fusion_math_cycles);
  rec.fusion_math_cycles = job->fusion_math_cycles;
  rec.rtree_cycles = job->rtree_cycles;
  rec.memory_cycles = job->memory_cycles;
  rec.error = job->error;
  rec.fusion_counters = job->frame;
  gmmap::FrameCounters fused = job->frame;
  // fuseLocal's counters hold the fusion part; add the free-space part of this engine.
  fused.free_space += c.free_space;
  fused.hellinger += c.hellinger;
  fused.gaussians += c.gaussians;
  rec.counters = fused;
  totals_ += fused;
  last_ = rec;
  local_.reset();
  if (job->error != 0) {
    reportError(job->error, job->error_info, GLEANMER_ACCEL_PAGE_GMGMT);
    return;
  }
  countFrame();
  reportFrameDone(eof.frame_index);
}

}  // namespace gleanmer::accel
