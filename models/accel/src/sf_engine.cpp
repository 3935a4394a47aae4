#include "gleanmer/accel/sf_engine.h"

namespace gleanmer::accel {

SfEngine::SfEngine(sc_core::sc_module_name name, const bus::Clock& clock, AccelRegisterBlock* regs,
                   const SfEngineConfig& config, SegmentFifo& input, ClusterFifo& output)
    : Engine(name, clock, regs, GLEANMER_ACCEL_PAGE_SF),
      config_(config),
      input_(input),
      output_(output) {
  setFifoProbes([this] { return input_.size(); }, [this] { return output_.size(); });
  addCounter(GLEANMER_SF_SEGMENTS, "SEGMENTS", [this] { return totals_.segments_in; });
  addCounter(GLEANMER_SF_CLUSTERS, "CLUSTERS", [this] { return totals_.clusters_kept; });
  addCounter(GLEANMER_SF_GAUSSIANS, "GAUSSIANS", [this] { return gaussians_.occupied_created; });
  SC_THREAD(run);
}

void SfEngine::run() {
  for (;;) {
    enter(in_frame_ ? EngineState::kStallIn : EngineState::kIdle);
    SegmentRow row = input_.pop();
    if (row.kind == SegmentRow::Kind::kEndOfFrame) {
      in_frame_ = false;
      forwardEndOfFrame(row, output_);
      continue;
    }
    syncToEdge();
    gmmap::SegmentFusion& kernel = kernel_.prepare(*row.setup);
    if (!in_frame_) {
      kernel.beginFrame();
      in_frame_ = true;
    }
    gmmap::SegmentFusionCounters c;
    completed_.clear();
    kernel.processRow(row.segments, row.last_row, completed_, c);
    // The occupied Gaussian of each completed cluster (FrameProcessor::completeCluster's first
    // half; the basis is FGBG's).
    ClusterRow out;
    out.frame_index = row.frame_index;
    out.setup = row.setup;
    gmmap::GaussianCounters g;
    for (const gmmap::Segment& cl : completed_) {
      gmmap::Gaussian gauss;
      if (!gmmap::makeOccupiedGaussian(cl.n, cl.w(), cl.s(), cl.j(), gauss, g)) continue;
      out.clusters.push_back(cl);
      out.gaussians.push_back(gauss);
    }
    totals_ += c;
    gaussians_ += g;
    work(sfRowCycles(config_.cost, c, g));
    if (!out.clusters.empty()) {
      enter(EngineState::kStallOut);
      output_.push(std::move(out));
    }
  }
}

}  // namespace gleanmer::accel
