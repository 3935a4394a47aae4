#include "gleanmer/accel/fusion_engine.h"

#include <algorithm>

namespace gleanmer::accel {

FusionEngine::FusionEngine(sc_core::sc_module_name name, const bus::Clock& clock,
                           AccelRegisterBlock* regs, const FusionEngineConfig& config,
                           FusionFifo& input, GmJobFifo& map_jobs)
    : Engine(name, clock, regs, GLEANMER_ACCEL_PAGE_FUSION),
      config_(config),
      input_(input),
      map_jobs_(map_jobs) {
  buffers_.resize(std::max<std::uint32_t>(config_.frame_buffers, 1));
  for (std::size_t i = 0; i < buffers_.size(); ++i)
    free_buffers_.push_back(i);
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
  SC_THREAD(intake);
  SC_THREAD(tail);
}

void FusionEngine::reset() {
  // Only while the accelerator is idle: no tail runs, so every buffer is free again.
  in_frame_ = false;
  completed_.clear();
  free_buffers_.clear();
  for (std::size_t i = 0; i < buffers_.size(); ++i) {
    buffers_[i].local.reset();
    free_buffers_.push_back(i);
  }
}

void FusionEngine::intakeEnter(EngineState s) {
  if (!tail_active_) enter(s);
}

void FusionEngine::intakeWork(std::uint64_t n) {
  if (!tail_active_) {
    work(n);
  } else if (n != 0) {
    wait(clock().cycles(n));
  }
}

void FusionEngine::intake() {
  for (;;) {
    intakeEnter(in_frame_ ? EngineState::kStallIn : EngineState::kIdle);
    // A new frame needs a free buffer: with all of them full the stages before this one stall
    // (the FIFO from FGBG fills), as on the chip.
    while (!in_frame_ && free_buffers_.empty())
      wait(buffer_freed_);
    FusionItem item = input_.pop();
    syncToEdge();
    const FrameSetup& s = *item.setup;
    if (!in_frame_) {
      if (s.kernel_epoch != epoch_) {
        slabs_ = std::make_shared<const gmmap::SlabTable>(s.config.intrinsics, s.params);
        epoch_ = s.kernel_epoch;
      }
      filling_ = free_buffers_.front();
      free_buffers_.pop_front();
      FrameBuffer& b = buffers_[filling_];
      if (b.slabs != slabs_) {  // a new kernel epoch since this buffer's last frame
        b.slabs = slabs_;
        b.fsb.emplace(s.params, *b.slabs);
      }
      b.fsb->begin();
      b.local = std::make_shared<gmmap::FrameGaussians>();
      b.counters = gmmap::FrameCounters{};
      in_frame_ = true;
    }
    FrameBuffer& b = buffers_[filling_];
    if (item.kind == FusionItem::Kind::kEndOfFrame) {
      in_frame_ = false;
      b.eof = item;
      completed_.push_back(filling_);
      frame_completed_.notify(sc_core::SC_ZERO_TIME);
      continue;
    }
    for (std::size_t i = 0; i < item.occupied.size(); ++i) {
      b.local->occupied.push_back(item.occupied[i]);
      b.fsb->addBasis(item.bases[i]);
    }
    intakeWork(item.bases.size() * config_.basis_cycles);
  }
}

void FusionEngine::tail() {
  for (;;) {
    while (completed_.empty())
      wait(frame_completed_);
    const std::size_t i = completed_.front();
    completed_.pop_front();
    tail_active_ = true;
    finishFrame(buffers_[i]);
    tail_active_ = false;
    buffers_[i].local.reset();
    free_buffers_.push_back(i);
    buffer_freed_.notify(sc_core::SC_ZERO_TIME);
    // The intake's state stands again (it was waiting for its input or for this buffer).
    enter(in_frame_ ? EngineState::kStallIn : EngineState::kIdle);
  }
}

void FusionEngine::finishFrame(FrameBuffer& b) {
  const FusionItem& eof = b.eof;
  if (eof.setup->progress->cancelled) {  // an error ended it: the map never sees it
    reportFrameDropped();
    return;
  }
  // Slab free-space Gaussians (camera frame).
  gmmap::FrameCounters& c = b.counters;
  b.fsb->finish(b.local->free, c.free_space, c.hellinger, c.gaussians);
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
  job->local = b.local;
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
  if (job->error != 0) {
    reportError(job->error, job->error_info, GLEANMER_ACCEL_PAGE_GMGMT);
    return;
  }
  countFrame();
  reportFrameDone(eof.frame_index);
}

}  // namespace gleanmer::accel
