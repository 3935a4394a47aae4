#pragma once
// TUM RGB-D layout: depth/<timestamp>.png (16-bit, `scale` units per metre, 5000 for TUM),
// depth.txt ("timestamp filename" lines), groundtruth.txt ("timestamp tx ty tz qx qy qz qw",
// camera-to-world, quaternion unit within 1e-3). Depth frames are paired with the ground-truth
// pose of nearest timestamp; frames without a pose within max_dt_s are skipped (logged).
//
// writeTum also writes gleanmer.json (intrinsics, depth scale, GMMap parameters, name); the
// reader uses it when present, else the reference code's TUM defaults (640x480, fx = fy = 525,
// cx = 319.5, cy = 239.5, scale 5000, preset "tum"). For other tools that read the TUM layout as
// the benchmark ships it, writeTum also writes rgb/<timestamp>.png (8-bit RGB: the depth colour
// map, depth_colormap.h), rgb.txt and associations.txt (associate.py's "ts_rgb rgb/x.png
// ts_depth depth/x.png" lines).
//
// An export of a scenario names it in gleanmer.json ("scenario": the built-in name or the
// absolute path of the scenario file, with its scene's primitive count and bounds); openTum then
// loads that scenario's scene as the sequence's exact ground truth (scene()), unless the scene no
// longer matches the recorded count and bounds (a warning; the sequence then has no scene).

#include <memory>
#include <string>

#include "gleanmer/scenarios/export_progress.h"
#include "gleanmer/scenarios/frame_source.h"

namespace gleanmer::scenarios {

std::unique_ptr<FrameSource> openTum(const std::string& dir, float max_dt_s = 0.02f);
// Writes the first `frames` frames (-1 = all) of `src` into `dir` (created if needed).
// Timestamps have 6 decimals, translations 6 decimals (1 um), quaternions 9 decimals.
// `progress(done, total)` is called after each frame written.
void writeTum(const FrameSource& src, const std::string& dir, int frames = -1,
              const ExportProgress& progress = {});

// The scenario an exported TUM sequence's gleanmer.json names (as loadScenario takes it), or ""
// if it names none.
std::string tumSequenceScenario(const std::string& dir);

}  // namespace gleanmer::scenarios
