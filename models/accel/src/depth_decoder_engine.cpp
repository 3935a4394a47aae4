#include "gleanmer/accel/depth_decoder_engine.h"

namespace gleanmer::accel {

DepthDecoderEngine::DepthDecoderEngine(sc_core::sc_module_name name, const bus::Clock& clock,
                                       AccelRegisterBlock* regs, const DepthDecoderConfig& config,
                                       io::DepthFifo& input, PointFifo& output)
    : Engine(name, clock, regs, GLEANMER_ACCEL_PAGE_DECODER),
      config_(config),
      input_(input),
      output_(output) {
  if (config_.pixels_per_cycle == 0) config_.pixels_per_cycle = 1;
  setFifoProbes([this] { return input_.size(); }, [this] { return output_.size(); });
  addCounter(GLEANMER_DECODER_ROWS, "ROWS", [this] { return totals_.rows; });
  addCounter(GLEANMER_DECODER_PIXELS, "PIXELS", [this] { return totals_.pixels; });
  addCounter(GLEANMER_DECODER_VALID, "VALID", [this] { return totals_.valid_pixels; });
  SC_THREAD(run);
}

void DepthDecoderEngine::start(const FrameConfig& frame, FrameSetupPtr setup) {
  pending_.emplace_back(frame, std::move(setup));
  start_event_.notify(sc_core::SC_ZERO_TIME);
}

void DepthDecoderEngine::run() {
  for (;;) {
    enter(EngineState::kIdle);
    while (pending_.empty())
      wait(start_event_);
    frame_config_ = pending_.front().first;
    setup_ = std::move(pending_.front().second);
    pending_.pop_front();
    running_ = true;
    frame_ = DecoderFrameCounters{};
    const bool ok = decodeFrame();
    running_ = false;
    if (ok) countFrame();
  }
}

bool DepthDecoderEngine::decodeFrame() {
  const FrameConfig& cfg = frame_config_;
  const gmmap::CameraIntrinsics& k = cfg.intrinsics;
  // The golden kernel, rebuilt only when the intrinsics or the range change (its per-column ray
  // slopes are a function of them).
  if (!kernel_ || kernel_k_.width != k.width || kernel_k_.height != k.height ||
      kernel_k_.fx != k.fx || kernel_k_.fy != k.fy || kernel_k_.cx != k.cx ||
      kernel_k_.cy != k.cy || kernel_max_depth_ != cfg.max_depth) {
    kernel_.emplace(k, cfg.max_depth);
    kernel_k_ = k;
    kernel_max_depth_ = cfg.max_depth;
  }
  const auto width = static_cast<std::uint32_t>(k.width);
  const auto height = static_cast<std::uint32_t>(k.height);
  const std::uint64_t row_cycles =
      (std::uint64_t{width} + config_.pixels_per_cycle - 1) / config_.pixels_per_cycle;
  const bool watchdog = config_.input_timeout_cycles != 0;
  const sc_core::sc_time timeout = clock().cycles(config_.input_timeout_cycles);
  syncToEdge();
  const std::uint64_t stall_in0 = cycles(EngineState::kStallIn);
  const std::uint64_t stall_out0 = cycles(EngineState::kStallOut);
  const std::uint64_t busy0 = cycles(EngineState::kBusy);
  auto close = [&] {
    frame_.stall_in_cycles = cycles(EngineState::kStallIn) - stall_in0;
    frame_.stall_out_cycles = cycles(EngineState::kStallOut) - stall_out0;
    frame_.busy_cycles = cycles(EngineState::kBusy) - busy0;
    if (setup_) setup_->progress->decoded = frame_;
  };

  metres_.resize(width);
  for (std::uint32_t v = 0; v < height; ++v) {
    io::DepthRow row;
    enter(EngineState::kStallIn);
    if (!watchdog) {
      row = input_.pop();
    } else if (!input_.pop(row, timeout)) {
      close();
      reportError(GLEANMER_ACCEL_ERR_INPUT_TIMEOUT, v);
      return false;
    }
    syncToEdge();
    if (row.kind == io::DepthRow::Kind::kAbort) {
      close();
      reportError(GLEANMER_ACCEL_ERR_STREAM_ABORT, v);
      return false;
    }
    if (row.units.size() != width || row.v != v) {
      close();
      reportError(GLEANMER_ACCEL_ERR_ROW_MISMATCH, v);
      return false;
    }
    if (v == 0) frame_.frame_index = row.frame_index;
    // The arithmetic of the golden model: units -> metres, then back-projection of the row.
    PointRow out;
    out.frame_index = row.frame_index;
    out.v = v;
    out.height = height;
    out.pixels = width;
    out.setup = setup_;
    for (std::uint32_t u = 0; u < width; ++u)
      metres_[u] = kernel_->metresFromUnits(row.units[u], cfg.depth_scale);
    gmmap::DecodeCounters c;
    kernel_->backProjectRow(metres_.data(), k.width, static_cast<int>(v), out.points, c);
    frame_.decode += c;
    totals_ += c;
    work(row_cycles);
    enter(EngineState::kStallOut);
    output_.push(std::move(out));
  }
  PointRow eof;
  eof.kind = PointRow::Kind::kEndOfFrame;
  eof.frame_index = frame_.frame_index;
  eof.v = height;
  eof.height = height;
  eof.setup = setup_;
  output_.push(std::move(eof));
  close();
  return true;
}

}  // namespace gleanmer::accel
