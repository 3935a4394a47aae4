#pragma once
// Accelerator: the GMMap accelerator's top (docs/architecture.md "Accelerator engines") at
// GLEANMER_ACCEL_BASE.
//   - AccelRegisterBlock: the 64 KB register window (top page + one page per engine; layout in
//     sw-driver/include/gleanmer/accel_regs.h, docs/registers.md).
//   - Top page: id/version, control (START_FRAME, START_QUERY, RESET, FLUSH), status (busy,
//     done, error code and engine), interrupt enable/status (done and error lines to the
//     interrupt controller), per-frame counters, pose, intrinsics, depth scale, max depth,
//     thresholds, the chip's options and the current phase.
//   - Engines (docs/accelerator.md), all in the accelerator's clock domain:
//       depth decoder -> SS -> SF -> FGBG -> fusion -> Gaussian management (R-tree + cache, the
//       map in the global buffer over AXI)  <- regression unit (query input/output FIFOs)
//     joined by bounded StreamFifos sized like the chip's buffers.
// START_FRAME checks the configuration (BAD_CONFIG with the offending register offset in
// ERROR_INFO: camera, pose, thresholds), snapshots it into a FrameSetup and queues it at the
// decoder; the frame is DONE when the fusion engine has committed it to the map, or ends in
// ERROR when an engine reports one (BUFFER_FULL: the map did not fit, the frame is rolled back).
// Up to `frame_pipeline_depth` frames are in flight at once (STATUS.READY: START_FRAME is taken
// now): with 2, frame N+1's pixels stream while frame N is fused. An error cancels every other
// frame in flight: they still stream through (the depth stream stays aligned) and are dropped
// before their fusion; one whose fusion had begun is committed and counted in FRAMES_DONE.
// START_QUERY answers REGRESSION_COUNT coordinates from the query input FIFO. FLUSH writes the
// cache back.
//
// Clock and corner per phase: the accelerator clock runs at the construction frequency
// (125 MHz) for frames and flushes and at the query frequency (250 MHz) for START_QUERY; the
// register page itself answers at the bus clock. Residency per engine and state is kept per
// phase (phaseResidency) for the energy model.
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <systemc>
#include <utility>
#include <vector>

#include "gleanmer/accel/depth_decoder_engine.h"
#include "gleanmer/accel/engine.h"
#include "gleanmer/accel/engine_streams.h"
#include "gleanmer/accel/fgbg_engine.h"
#include "gleanmer/accel/frame_config.h"
#include "gleanmer/accel/fusion_engine.h"
#include "gleanmer/accel/gaussian_management_engine.h"
#include "gleanmer/accel/register_block.h"
#include "gleanmer/accel/regression_engine.h"
#include "gleanmer/accel/sf_engine.h"
#include "gleanmer/accel/ss_engine.h"
#include "gleanmer/core/clock.h"
#include "gleanmer/core/interrupt_line.h"
#include "gleanmer/io/streams.h"

namespace gleanmer::accel {

struct AcceleratorConfig {
  std::uint32_t register_latency_cycles = 1;  // bus clock cycles per register access
  double construction_hz = 125e6;             // design: construction corner
  double query_hz = 250e6;                    // design: query corner
  AcceleratorOptions options;
  DepthDecoderConfig decoder;
  std::size_t decoder_out_fifo_rows = 4;  // decoder -> SS (rows of points)
  SsEngineConfig ss;
  std::size_t ss_out_fifo_rows = 8;  // SS -> SF line-segment buffer (rows of segments)
  SfEngineConfig sf;
  std::size_t sf_out_fifo_entries = 4;  // SF -> FGBG (rows of completed clusters)
  FgbgEngineConfig fgbg;
  std::size_t fgbg_out_fifo_entries = 4;  // FGBG -> fusion (batches of Gaussians + bases)
  FusionEngineConfig fusion;
  GaussianManagementConfig gm;
  std::size_t gm_job_fifo_entries = 2;  // requests queued at the Gaussian management engine
  // Frames in flight at once: 1 fuses a frame before the next frame's pixels; 2 decodes frame
  // N+1 while frame N is fused (the fusion engine has as many local-Gaussian frame buffers).
  std::uint32_t frame_pipeline_depth = 2;
  RegressionEngineConfig regression;
  // Rows the SS unit interleaves when options.slope is exact (ss.cost.interleave_rows is this
  // with the exact slope and 1 with the approximation: resolveInterleave()).
  std::uint32_t ss_exact_interleave_rows = 4;

  void resolveInterleave() {
    ss.cost.interleave_rows =
        options.slope == gmmap::SlopeMode::kExact ? ss_exact_interleave_rows : 1u;
  }
  // The accel.* keys (relative: "cache.ways", "ss.slope", ...): the chip's options, the engines'
  // cost models, FIFO sizes and the Gaussian cache.
  static const config::Fields<AcceleratorConfig>& fields();
};

// One frame (or query phase, or flush) as the accelerator saw it (accelerator clock cycles).
struct AccelFrameRecord {
  enum class Kind : std::uint8_t { kFrame, kQuery, kFlush };
  Kind kind = Kind::kFrame;
  std::uint32_t frame_index = 0;
  std::uint64_t start_cycle = 0;
  std::uint64_t end_cycle = 0;
  // FRAME_CYCLES: the cycles this frame added to the accelerator's busy time, end - max(start,
  // the previous frame's end); its latency (end - start) when frames do not overlap.
  std::uint64_t cycles = 0;
  std::uint64_t latency_cycles = 0;  // end - start
  gmmap::DecodeCounters decode;
  std::uint64_t stall_in_cycles = 0;
  std::uint64_t stall_out_cycles = 0;
  std::uint32_t error = 0;         // GLEANMER_ACCEL_ERR_*
  std::uint64_t map_occupied = 0;  // map after the frame
  std::uint64_t map_free = 0;
  std::uint32_t map_high_water = 0;
};

enum class AccelPhase : std::uint8_t { kConstruction = 0, kQuery = 1 };
inline constexpr std::size_t kAccelPhases = 2;
const char* accelPhaseName(AccelPhase p);  // "construction", "query"

class Accelerator : public sc_core::sc_module, private EngineHost {
 public:
  // The depth input FIFO feeds the decoder; query_in/query_out connect the regression unit to
  // the query IO pages (nullptr: internal FIFOs nobody fills, for decoder-only benches).
  Accelerator(sc_core::sc_module_name name, const bus::Clock& bus_clock,
              const AcceleratorConfig& config, io::DepthFifo& depth_input,
              io::QueryFifo* query_in = nullptr, io::ResultFifo* query_out = nullptr);
  ~Accelerator() override;

  AccelRegisterBlock& registers() { return *regs_; }  // bind registers().socket to the bus
  // Bind gm().memory().socket to the bus (the "gm" master).
  GaussianManagementEngine& gm() { return *gm_; }
  const GaussianManagementEngine& gm() const { return *gm_; }
  bus::InterruptLine& doneLine() { return done_line_; }
  bus::InterruptLine& errorLine() { return error_line_; }
  const bus::Clock& clock() const { return clock_; }
  DepthDecoderEngine& decoder() { return *decoder_; }
  SsEngine& ss() { return *ss_; }
  SfEngine& sf() { return *sf_; }
  FgbgEngine& fgbg() { return *fgbg_; }
  FusionEngine& fusion() { return *fusion_; }
  RegressionEngine& regression() { return *regression_; }
  const FusionEngine& fusion() const { return *fusion_; }
  const RegressionEngine& regression() const { return *regression_; }
  PointFifo& decoderOutput() { return *decoder_out_; }
  const std::vector<AccelFrameRecord>& frames() const { return frames_; }
  // Called (in the simulation, at the end of every frame, query phase or flush, after the record
  // is stored) with the record: progress display, tests. Must not wait.
  void setRecordObserver(std::function<void(const AccelFrameRecord&)> observer) {
    observer_ = std::move(observer);
  }
  // Called (in the simulation, at the command that changes the phase, before the change) with
  // the phase that ends: whoever books work per phase (the SoC's CPU activity) closes its
  // interval there. Must not wait.
  void setPhaseObserver(std::function<void(AccelPhase ending)> observer) {
    phase_observer_ = std::move(observer);
  }
  const AcceleratorConfig& config() const { return config_; }
  AccelPhase phase() const { return phase_; }

  std::uint32_t status() const;
  // A frame, query phase or flush in flight (frames cancelled by an error included).
  bool busy() const { return busy_ || !in_flight_.empty(); }
  // START_FRAME would be taken now (STATUS.READY).
  bool readyForFrame() const;

  // Every engine (for residency and reports): (component name in the power vocabulary, engine).
  std::vector<std::pair<const char*, const Engine*>> engines() const;
  // Cycles per (engine, state) spent in `phase` so far (accelerator clock of that phase).
  std::uint64_t phaseResidency(AccelPhase phase, std::size_t engine, EngineState state) const;
  // Accelerator clock cycles spent in `phase` so far (from the first command of the phase).
  std::uint64_t phaseCycles(AccelPhase phase) const;

  // Activity for the energy model (power vocabulary: component, action, count) of the depth
  // decoder, and residency per engine state over the whole run (component, state, cycles).
  void forEachActivity(const std::function<void(const char*, const char*, std::uint64_t)>& f) const;

 private:
  void build(io::DepthFifo& depth_input, io::QueryFifo* query_in, io::ResultFifo* query_out);
  void engineError(unsigned page, std::uint32_t code, std::uint32_t info) override;
  void engineFrameDone(unsigned page, std::uint32_t frame_index) override;
  void engineFrameDropped(unsigned page) override;
  // Ends the frame `rec` (decoder counters `d`) with `error`, cancelling every other frame in
  // flight.
  void failFrame(AccelFrameRecord rec, const DecoderFrameCounters& d, std::uint32_t error,
                 unsigned page, std::uint32_t info);
  // Stores a finished record (frame, query phase or flush) and raises DONE or ERROR.
  void close(AccelFrameRecord& rec, std::uint32_t error, unsigned page, std::uint32_t info);
  bool control(std::uint32_t value);
  bool startFrame();
  bool startQuery();
  bool startFlush();
  void switchPhase(AccelPhase p);
  void finish(std::uint32_t error, unsigned page, std::uint32_t info);
  void updateLines();
  void addTopRegister(std::uint32_t offset, const char* name, std::uint32_t* storage);
  void snapshotPhase();

  const bus::Clock& bus_clock_;
  AcceleratorConfig config_;
  bus::Clock clock_;
  std::unique_ptr<AccelRegisterBlock> regs_;
  std::unique_ptr<PointFifo> decoder_out_;
  std::unique_ptr<SegmentFifo> ss_out_;
  std::unique_ptr<ClusterFifo> sf_out_;
  std::unique_ptr<FusionFifo> fgbg_out_;
  std::unique_ptr<GmJobFifo> gm_jobs_;
  std::unique_ptr<io::QueryFifo> own_query_in_;
  std::unique_ptr<io::ResultFifo> own_query_out_;
  std::unique_ptr<DepthDecoderEngine> decoder_;
  std::unique_ptr<SsEngine> ss_;
  std::unique_ptr<SfEngine> sf_;
  std::unique_ptr<FgbgEngine> fgbg_;
  std::unique_ptr<FusionEngine> fusion_;
  std::unique_ptr<GaussianManagementEngine> gm_;
  std::unique_ptr<RegressionEngine> regression_;
  bus::InterruptLine done_line_{"accel_done"};
  bus::InterruptLine error_line_{"accel_error"};

  // A frame between START_FRAME and its end (DONE, ERROR, or dropped after a cancel).
  struct InFlightFrame {
    FrameSetupPtr setup;
    AccelFrameRecord record;
    bool cancelled() const { return setup->progress->cancelled; }
  };

  // Top page state.
  bool busy_ = false;  // a query phase or a flush in flight
  std::deque<InFlightFrame> in_flight_;
  std::uint64_t last_frame_end_ = 0;
  bool done_ = false;
  std::uint32_t error_code_ = 0;
  std::uint32_t error_page_ = 0;
  std::uint32_t error_info_ = 0;
  std::uint32_t irq_enable_ = 0;
  std::uint32_t irq_status_ = 0;
  std::uint32_t frame_index_ = 0;
  std::uint32_t frames_done_ = 0;
  std::array<std::uint32_t, GLEANMER_ACCEL_POSE_WORDS> pose_{};
  std::uint32_t width_ = 0, height_ = 0;
  std::uint32_t fx_ = 0, fy_ = 0, cx_ = 0, cy_ = 0, depth_scale_ = 0, max_depth_ = 0;
  std::array<std::uint32_t, GLEANMER_THR_COUNT> thresholds_{};
  std::uint64_t kernel_epoch_ = 0;
  FrameSetupPtr last_setup_;
  AccelFrameRecord current_;
  AccelFrameRecord last_;
  std::vector<AccelFrameRecord> frames_;
  std::function<void(const AccelFrameRecord&)> observer_;
  std::function<void(AccelPhase)> phase_observer_;

  // Per-phase residency: cycles accumulated in closed phase intervals + the open interval's
  // start snapshot.
  AccelPhase phase_ = AccelPhase::kConstruction;
  static constexpr std::size_t kEngines = 7;
  std::array<std::array<std::array<std::uint64_t, kEngineStates>, kEngines>, kAccelPhases>
      phase_res_{};
  std::array<std::array<std::uint64_t, kEngineStates>, kEngines> open_res_{};
  std::array<std::uint64_t, kAccelPhases> phase_cycles_{};
  std::uint64_t open_cycle_ = 0;
};

}  // namespace gleanmer::accel
