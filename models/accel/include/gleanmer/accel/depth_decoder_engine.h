#pragma once
// DepthDecoderEngine: the first accelerator engine (docs/architecture.md "Accelerator engines";
// register page GLEANMER_ACCEL_PAGE_DECODER). Per frame, started by the top page with a
// FrameConfig:
//   for each of the HEIGHT rows: pop the row from the depth input FIFO (stall_in while it is
//   empty, INPUT_TIMEOUT after `input_timeout_cycles`), check it (ROW_MISMATCH if its width or
//   row index differs from the configuration, STREAM_ABORT on the depth input's abort marker),
//   decode and back-project it with the golden model's kernel (gmmap::DepthDecoder: units /
//   depth scale, validity against max depth, p = ((u - cx)/fx d, (v - cy)/fy d, d)), charge
//   ceil(WIDTH / pixels_per_cycle) cycles of its clock (the construction clock), and push the
//   row of points to its output FIFO toward the SS unit (stall_out while it is full); then the
//   end-of-frame marker.
// The points are therefore bit-identical to the golden back-projection by construction. Plain
// counters (pixels, valid pixels, no return, too far, rows, busy and stall cycles) per frame and
// in total feed the energy model (activity depth_decoder.pixel_decoded / point_backprojected).
#include <cstdint>
#include <deque>
#include <optional>
#include <systemc>
#include <utility>

#include "gleanmer/accel/engine.h"
#include "gleanmer/accel/frame_config.h"
#include "gleanmer/gmmap/counters.h"
#include "gleanmer/io/streams.h"

namespace gleanmer::accel {

struct DepthDecoderConfig {
  std::uint32_t pixels_per_cycle = 1;
  std::uint64_t input_timeout_cycles = 1000000;  // 0 = wait for input forever
};

class DepthDecoderEngine : public Engine {
 public:
  SC_HAS_PROCESS(DepthDecoderEngine);
  DepthDecoderEngine(sc_core::sc_module_name name, const bus::Clock& clock,
                     AccelRegisterBlock* regs, const DepthDecoderConfig& config,
                     io::DepthFifo& input, PointFifo& output);

  // Queues a frame (the top page calls this at START_FRAME): it starts when the frames queued
  // before it have been decoded.
  void start(const FrameConfig& frame, FrameSetupPtr setup = nullptr);
  bool running() const { return running_ || !pending_.empty(); }

  const DecoderFrameCounters& frameCounters() const { return frame_; }  // current or last
  const FrameSetupPtr& currentSetup() const { return setup_; }          // current or last
  const gmmap::DecodeCounters& totals() const { return totals_; }
  const DepthDecoderConfig& config() const { return config_; }

 private:
  void run();
  bool decodeFrame();

  DepthDecoderConfig config_;
  io::DepthFifo& input_;
  PointFifo& output_;
  std::deque<std::pair<FrameConfig, FrameSetupPtr>> pending_;
  FrameConfig frame_config_;
  FrameSetupPtr setup_;
  sc_core::sc_event start_event_;
  bool running_ = false;
  DecoderFrameCounters frame_;
  gmmap::DecodeCounters totals_;
  std::optional<gmmap::DepthDecoder> kernel_;
  gmmap::CameraIntrinsics kernel_k_;
  float kernel_max_depth_ = 0.0f;
  std::vector<float> metres_;
};

}  // namespace gleanmer::accel
