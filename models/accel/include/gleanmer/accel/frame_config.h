#pragma once
// What flows between the accelerator's engines, and the per-frame configuration the top page
// hands them at START_FRAME (a snapshot of the registers, so firmware may reprogram them for the
// next frame while this one runs).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "gleanmer/accel_regs.h"
#include "gleanmer/core/stream_fifo.h"
#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/depth_decoder.h"
#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/types.h"

namespace gleanmer::accel {

struct FrameConfig {
  gmmap::CameraIntrinsics intrinsics;
  float depth_scale = 5000.0f;                                  // units per metre
  float max_depth = 20.0f;                                      // metres
  std::array<std::uint32_t, GLEANMER_ACCEL_POSE_WORDS> pose{};  // float32 bit patterns
  std::array<std::uint32_t, GLEANMER_THR_COUNT> thresholds{};   // GLEANMER_THR_* words
};

// The per-frame configuration every engine works with: the register snapshot, the golden model's
// parameters (thresholds from the registers + the chip's options), the camera pose.
// `kernel_epoch` changes whenever intrinsics or parameters change, so an engine rebuilds its
// kernel objects only then.
// The depth decoder's counters of one frame.
struct DecoderFrameCounters {
  std::uint32_t frame_index = 0;
  gmmap::DecodeCounters decode;
  std::uint64_t busy_cycles = 0;
  std::uint64_t stall_in_cycles = 0;
  std::uint64_t stall_out_cycles = 0;
};

// What becomes of one frame on its way through the engines. With frames in flight at once
// (accel.frame_pipeline_depth) the decoder may already work on the next frame when this one is
// committed, so its counters travel with the frame. `cancelled`: an error ended the frames in
// flight; the engines still stream its rows (the depth stream stays aligned) and the fusion
// engine drops it before its fusion, so the map never sees it.
struct FrameProgress {
  DecoderFrameCounters decoded;
  bool cancelled = false;
};

struct FrameSetup {
  FrameConfig config;
  gmmap::GmmapParams params;
  gmmap::Pose pose;
  std::uint64_t kernel_epoch = 0;
  std::shared_ptr<FrameProgress> progress = std::make_shared<FrameProgress>();
};
using FrameSetupPtr = std::shared_ptr<const FrameSetup>;

// The chip's algorithm options (hardware build options, config accel.*): the parts of the
// golden model's parameters that are not registers.
struct AcceleratorOptions {
  gmmap::NumberFormat number_format = gmmap::NumberFormat::kFloat19;
  gmmap::FreeBasesMethod free_bases = gmmap::FreeBasesMethod::kOccupiedGaussians;
  gmmap::SlopeMode slope = gmmap::SlopeMode::kApproximate;
  // K representative rays per occupied Gaussian (gaussians method). The engines read K from the
  // FGBG_RAYS threshold register; the host writes this value into the frame-loop config block.
  int free_bases_rays = 7;
};

// The golden model's parameters of a frame: thresholds and extra parameters from the register
// snapshot, max depth, and the chip's options. The caller validates them (gmmap::validateParams).
gmmap::GmmapParams frameParams(const FrameConfig& config, const AcceleratorOptions& options);
// The inverse of frameParams for the register part: the GLEANMER_THR_* words of `p`.
std::array<std::uint32_t, GLEANMER_THR_COUNT> thresholdRegisters(const gmmap::GmmapParams& p);
// The pose registers (12 float32 words, row-major R then t) as a gmmap::Pose.
gmmap::Pose framePose(const FrameConfig& config);

// One row of back-projected points from the depth decoder toward the SS unit, or the
// end-of-frame marker after the last row.
struct PointRow {
  enum class Kind : std::uint8_t { kRow, kEndOfFrame };
  Kind kind = Kind::kRow;
  std::uint32_t frame_index = 0;
  std::uint32_t v = 0;                  // image row
  std::uint32_t height = 0;             // rows of the frame (the last row is height - 1)
  std::uint32_t pixels = 0;             // pixels of the row (valid or not)
  std::vector<gmmap::RowPoint> points;  // the row's valid pixels, in column order
  FrameSetupPtr setup;                  // the frame's configuration
};
using PointFifo = bus::StreamFifo<PointRow>;

}  // namespace gleanmer::accel
