#pragma once
// FusionEngine: the fusion engine (docs/architecture.md "Accelerator engines"; register page
// GLEANMER_ACCEL_PAGE_FUSION). Per frame: it collects the occupied Gaussians and free bases from
// FGBG (gmmap::FreeSpaceBuilder ::addBasis, in completion order), builds the slab free-space
// Gaussians at the end of the frame (FreeSpaceBuilder::finish: slab moments, unscented Hellinger
// merging), then hands the frame's local Gaussians to the Gaussian management engine, which fuses
// them into the map in the global buffer (gmmap::MapBuilder::fuseLocal: transform, local trees,
// Hellinger tests, moment matching, commit). The fusion math of that step (cost_model.h
// fusionCycles) and the R-tree/memory work run serially: the fusion engine waits for the map
// (stall_out) while the R-tree engine works, and the R-tree engine waits (stall_in) while the
// fusion math works. The fusion engine is the last stage of the frame pipeline: it reports the
// frame done (or the map's error: buffer full, bus error).
// Frame buffers (`frame_buffers`, accel.frame_pipeline_depth): the intake (bases into their slab
// buckets, occupied Gaussians into the local buffer) fills one frame buffer while the tail
// (free-space build, fusion into the map) works on a completed one. With one buffer the intake
// of frame N+1 waits for frame N's tail, and the stages before it stall behind it; with two,
// frame N+1's pixels stream while frame N is fused. Frames are fused in order either way, so
// the map is the same. The engine's residency follows the tail while one runs, else the intake.
// A frame cancelled by an error (FrameProgress::cancelled) is dropped at its end.
// Timing: per basis `basis_cycles`; free space: cost_model.h freeSpaceCycles.
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <systemc>
#include <vector>

#include "gleanmer/accel/cost_model.h"
#include "gleanmer/accel/engine.h"
#include "gleanmer/accel/engine_streams.h"
#include "gleanmer/gmmap/free_space.h"
#include "gleanmer/gmmap/slab_table.h"

namespace gleanmer::accel {

struct FusionEngineConfig {
  FusionCostParams cost;
  std::uint64_t basis_cycles = 1;   // a basis into its slab bucket
  std::uint32_t frame_buffers = 1;  // local-Gaussian frame buffers (frames held at once)
};

struct FusionFrameRecord {
  std::uint32_t frame_index = 0;
  gmmap::FrameCounters counters;  // free space + fuseLocal counters of the frame
  // The counters each step's cycles were charged for (cost_model.h freeSpaceCycles with
  // free_space_counters, fusionCycles with fusion_counters).
  gmmap::FrameCounters free_space_counters;
  gmmap::FrameCounters fusion_counters;
  std::uint64_t free_space_cycles = 0;
  std::uint64_t fusion_math_cycles = 0;
  std::uint64_t rtree_cycles = 0;
  std::uint64_t memory_cycles = 0;
  std::uint32_t error = 0;
};

class FusionEngine : public Engine {
 public:
  SC_HAS_PROCESS(FusionEngine);
  FusionEngine(sc_core::sc_module_name name, const bus::Clock& clock, AccelRegisterBlock* regs,
               const FusionEngineConfig& config, FusionFifo& input, GmJobFifo& map_jobs);

  // Counters of every frame (free space, fusion, R-trees, storage), summed.
  const gmmap::FrameCounters& totals() const { return totals_; }
  const FusionFrameRecord& lastFrame() const { return last_; }
  void reset();

 private:
  // A frame buffer: one frame's local Gaussians and its slab free-space builder.
  struct FrameBuffer {
    std::shared_ptr<const gmmap::SlabTable> slabs;  // the table `fsb` refers to
    std::optional<gmmap::FreeSpaceBuilder> fsb;
    std::shared_ptr<gmmap::FrameGaussians> local;
    gmmap::FrameCounters counters;
    FusionItem eof;
  };

  void intake();
  void tail();
  void finishFrame(FrameBuffer& b);
  // Intake work: busy cycles of the engine unless a tail runs (then the tail's state stands).
  void intakeWork(std::uint64_t n);
  void intakeEnter(EngineState s);

  FusionEngineConfig config_;
  FusionFifo& input_;
  GmJobFifo& map_jobs_;
  std::uint64_t epoch_ = ~0ull;
  // Built per kernel epoch; a tail still working on an older epoch's frame keeps its table.
  std::shared_ptr<const gmmap::SlabTable> slabs_;
  std::vector<FrameBuffer> buffers_;
  std::deque<std::size_t> free_buffers_;  // buffer indices the intake may fill
  std::deque<std::size_t> completed_;     // filled buffers waiting for the tail, in order
  std::size_t filling_ = 0;               // the buffer the intake fills while in_frame_
  bool in_frame_ = false;
  bool tail_active_ = false;
  sc_core::sc_event buffer_freed_;
  sc_core::sc_event frame_completed_;
  FusionFrameRecord last_;
  gmmap::FrameCounters totals_;
  sc_core::sc_event job_ready_;
  bool job_returned_ = false;
};

}  // namespace gleanmer::accel
