#pragma once
// FgbgEngine: the free Gaussian bases generation unit (docs/architecture.md "Accelerator engines";
// register page GLEANMER_ACCEL_PAGE_FGBG). For each occupied Gaussian SF created it makes the
// free-space basis with the golden kernel: from the cluster's per-pixel ray sums (segments method,
// the baseline: gmmap::freeBasisFromCluster) or from K representative rays sampled from the
// Gaussian (gaussians method, Gleanmer: gmmap::freeBasisFromGaussian), and hands Gaussians and
// bases to fusion. Timing: cost_model.h fgbgCycles (per basis, per sampled ray).
#include <cstdint>
#include <optional>
#include <systemc>

#include "gleanmer/accel/cost_model.h"
#include "gleanmer/accel/engine.h"
#include "gleanmer/accel/engine_streams.h"
#include "gleanmer/gmmap/slab_table.h"

namespace gleanmer::accel {

struct FgbgEngineConfig {
  FgbgCostParams cost;
};

class FgbgEngine : public Engine {
 public:
  SC_HAS_PROCESS(FgbgEngine);
  FgbgEngine(sc_core::sc_module_name name, const bus::Clock& clock, AccelRegisterBlock* regs,
             const FgbgEngineConfig& config, ClusterFifo& input, FusionFifo& output);

  const gmmap::FreeSpaceCounters& totals() const { return totals_; }
  void reset() { in_frame_ = false; }

 private:
  void run();

  FgbgEngineConfig config_;
  ClusterFifo& input_;
  FusionFifo& output_;
  std::uint64_t epoch_ = ~0ull;
  std::optional<gmmap::SlabTable> slabs_;
  bool in_frame_ = false;
  std::uint32_t method_ = 0;
  gmmap::FreeSpaceCounters totals_;
};

}  // namespace gleanmer::accel
