#pragma once
// The frame-loop firmware's config block (struct gleanmer_config_block, accel_regs.h) filled from
// a frame source: `gleanmer-vp run --scenario` writes it into the firmware's
// `gleanmer_config_block` symbol through the SRAM backdoor before reset (docs/architecture.md,
// "Frame-loop firmware").
#include <cstdint>

#include "gleanmer/accel/frame_config.h"
#include "gleanmer/accel_regs.h"
#include "gleanmer/io/frame_source.h"

namespace gleanmer::platform {

// Intrinsics and thresholds (and the other GMMap parameters the accelerator takes from
// registers) from the source, the depth scale of its first frame (`depth_scale`, units per
// metre), the source's frame count, `report_every`, and the query phase (coordinates after the
// frames, 0 = none; regression batch, 0 = the accelerator's reset value).
gleanmer_config_block configBlockFor(const io::FrameSource& source, float depth_scale,
                                     std::uint32_t report_every,
                                     std::uint32_t query_coordinates = 0,
                                     std::uint32_t query_batch = 0);
// The chip options the firmware programs as thresholds: K (accel.fgbg.rays) into FGBG_RAYS,
// in place of the source's.
void applyChipOptions(gleanmer_config_block& block, const accel::AcceleratorOptions& options);
// The thresholds array of a config block for GMMap parameters `p` (GLEANMER_THR_* order).
void fillThresholds(const gmmap::GmmapParams& p, std::uint32_t* thresholds);

}  // namespace gleanmer::platform
