#include "gleanmer/accel/fgbg_engine.h"

#include "gleanmer/gmmap/free_space.h"

namespace gleanmer::accel {

FgbgEngine::FgbgEngine(sc_core::sc_module_name name, const bus::Clock& clock,
                       AccelRegisterBlock* regs, const FgbgEngineConfig& config, ClusterFifo& input,
                       FusionFifo& output)
    : Engine(name, clock, regs, GLEANMER_ACCEL_PAGE_FGBG),
      config_(config),
      input_(input),
      output_(output) {
  setFifoProbes([this] { return input_.size(); }, [this] { return output_.size(); });
  addCounter(GLEANMER_FGBG_BASES, "BASES", [this] { return totals_.bases; });
  addCounter(GLEANMER_FGBG_RAYS, "RAYS", [this] { return totals_.rays_sampled; });
  addReadOnly(GLEANMER_FGBG_METHOD, "METHOD", [this] { return method_; });
  SC_THREAD(run);
}

void FgbgEngine::run() {
  for (;;) {
    enter(in_frame_ ? EngineState::kStallIn : EngineState::kIdle);
    ClusterRow row = input_.pop();
    if (row.kind == ClusterRow::Kind::kEndOfFrame) {
      in_frame_ = false;
      forwardEndOfFrame(row, output_);
      continue;
    }
    FusionItem out;
    out.frame_index = row.frame_index;
    out.setup = row.setup;
    in_frame_ = true;
    syncToEdge();
    const FrameSetup& s = *row.setup;
    if (s.kernel_epoch != epoch_) {
      slabs_.emplace(s.config.intrinsics, s.params);
      epoch_ = s.kernel_epoch;
    }
    const bool pixel_rays = s.params.free_bases == gmmap::FreeBasesMethod::kPixelRays;
    method_ = pixel_rays ? 0u : 1u;
    gmmap::FreeSpaceCounters c;
    out.occupied = std::move(row.gaussians);
    out.bases.reserve(out.occupied.size());
    for (std::size_t i = 0; i < out.occupied.size(); ++i) {
      c.bases += 1;
      out.bases.push_back(pixel_rays ? gmmap::freeBasisFromCluster(row.clusters[i])
                                     : gmmap::freeBasisFromGaussian(
                                           out.occupied[i], s.params.free_bases_rays, *slabs_, c));
    }
    totals_ += c;
    work(fgbgCycles(config_.cost, c.bases, c.rays_sampled));
    enter(EngineState::kStallOut);
    output_.push(std::move(out));
  }
}

}  // namespace gleanmer::accel
