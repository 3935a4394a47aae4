#include "gleanmer/platform/config_block.h"

#include <algorithm>

#include "gleanmer/accel/frame_config.h"

namespace gleanmer::platform {

gleanmer_config_block configBlockFor(const io::FrameSource& source, float depth_scale,
                                     std::uint32_t report_every, std::uint32_t query_coordinates,
                                     std::uint32_t query_batch) {
  gleanmer_config_block b{};
  b.magic = GLEANMER_CONFIG_MAGIC;
  b.version = GLEANMER_CONFIG_VERSION;
  b.size = sizeof(gleanmer_config_block);
  b.frames = static_cast<std::uint32_t>(source.frameCount());
  b.report_every = report_every;
  const gmmap::CameraIntrinsics& k = source.intrinsics();
  b.width = static_cast<std::uint32_t>(k.width);
  b.height = static_cast<std::uint32_t>(k.height);
  b.fx = k.fx;
  b.fy = k.fy;
  b.cx = k.cx;
  b.cy = k.cy;
  b.depth_scale = depth_scale;
  const gmmap::GmmapParams& p = source.params();
  b.max_depth = p.max_depth;
  fillThresholds(p, b.thresholds);
  b.query_coordinates = query_coordinates;
  b.query_batch = query_batch;
  return b;
}

void applyChipOptions(gleanmer_config_block& block, const accel::AcceleratorOptions& options) {
  block.thresholds[GLEANMER_THR_FGBG_RAYS] = static_cast<std::uint32_t>(options.free_bases_rays);
}

void fillThresholds(const gmmap::GmmapParams& p, std::uint32_t* t) {
  // The same registers the accelerator's threshold page holds (one encoding, in models/accel).
  const auto regs = accel::thresholdRegisters(p);
  std::copy(regs.begin(), regs.end(), t);
}

}  // namespace gleanmer::platform
