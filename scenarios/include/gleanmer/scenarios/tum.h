#pragma once
// TUM RGB-D layout: depth/<timestamp>.png (16-bit, `scale` units per metre, 5000 for TUM),
// depth.txt ("timestamp filename" lines), groundtruth.txt ("timestamp tx ty tz qx qy qz qw",
// camera-to-world, quaternion unit within 1e-3). Depth frames are paired with the ground-truth
// pose of nearest timestamp; frames without a pose within max_dt_s are skipped (logged).
//
// writeTum also writes gleanmer.json (intrinsics, depth scale, GMMap parameters, name); the
// reader uses it when present, else the reference code's TUM defaults (640x480, fx = fy = 525,
// cx = 319.5, cy = 239.5, scale 5000, preset "tum").

#include <memory>
#include <string>

#include "gleanmer/scenarios/frame_source.h"

namespace gleanmer::scenarios {

std::unique_ptr<FrameSource> openTum(const std::string& dir, float max_dt_s = 0.02f);
// Writes the first `frames` frames (-1 = all) of `src` into `dir` (created if needed).
// Timestamps have 6 decimals, translations 6 decimals (1 um), quaternions 9 decimals.
void writeTum(const FrameSource& src, const std::string& dir, int frames = -1);

}  // namespace gleanmer::scenarios
