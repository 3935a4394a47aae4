#pragma once
// SfEngine: the segment fusion unit (docs/architecture.md "Accelerator engines"; register page
// GLEANMER_ACCEL_PAGE_SF). Per row of segments from SS it runs the golden kernel
// (gmmap::SegmentFusion::processRow: the row's segments against the incomplete clusters) and, for
// each kept cluster the row completed, the occupied Gaussian (gmmap::makeOccupiedGaussian: mean and
// covariance from the cluster sums, Cholesky); rows that completed clusters go on to FGBG with
// their Gaussians. Timing: cost_model.h sfRowCycles (per segment, per segment x cluster overlap
// test, per merge and on-plane test, per Gaussian created).
#include <cstdint>
#include <systemc>
#include <vector>

#include "gleanmer/accel/cost_model.h"
#include "gleanmer/accel/engine.h"
#include "gleanmer/accel/engine_streams.h"
#include "gleanmer/accel/epoch_kernel.h"
#include "gleanmer/gmmap/segment_fusion.h"

namespace gleanmer::accel {

struct SfEngineConfig {
  SfCostParams cost;
};

class SfEngine : public Engine {
 public:
  SC_HAS_PROCESS(SfEngine);
  SfEngine(sc_core::sc_module_name name, const bus::Clock& clock, AccelRegisterBlock* regs,
           const SfEngineConfig& config, SegmentFifo& input, ClusterFifo& output);

  const gmmap::SegmentFusionCounters& totals() const { return totals_; }
  const gmmap::GaussianCounters& gaussianTotals() const { return gaussians_; }
  void reset() { in_frame_ = false; }

 private:
  void run();

  SfEngineConfig config_;
  SegmentFifo& input_;
  ClusterFifo& output_;
  EpochKernel<gmmap::SegmentFusion> kernel_;
  bool in_frame_ = false;
  std::vector<gmmap::Segment> completed_;
  gmmap::SegmentFusionCounters totals_;
  gmmap::GaussianCounters gaussians_;
};

}  // namespace gleanmer::accel
