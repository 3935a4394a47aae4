#pragma once
// TartanAir layout: depth_left/NNNNNN_left_depth.npy (float32 metres, 480x640) and
// pose_left.txt (one "tx ty tz qx qy qz qw" line per frame: the camera body pose in a NED world,
// body axes x forward, y right, z down).
//
// Reading follows GMMap's reference code (decision 0019): pose = (R_ned * M, t_ned) with
// M = [[0,0,1],[1,0,0],[0,1,0]], which turns the body axes into the camera's optical axes
// (x right, y down, z forward); the world stays NED. Depth is quantised to 16 bits with
// `depth_scale` units per metre; 0 and depths beyond 65535 units (TartanAir's sky) become
// "no return"; NaN, infinite or negative depths are errors naming the file and pixel.
//
// Writing is the inverse, with the scenario's z-up world turned into NED: world_ned =
// W * world with W = [[0,1,0],[1,0,0],[0,0,-1]] (north = y, east = x, down = -z), so a written
// sequence is a genuine NED trajectory. Reading it back therefore gives poses W * T (see
// nedFromSceneWorld). gleanmer.json holds intrinsics, depth scale, GMMap parameters, timestamps.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "gleanmer/scenarios/export_progress.h"
#include "gleanmer/scenarios/frame_source.h"

namespace gleanmer::scenarios {

// TartanAir has no timestamps; without gleanmer.json frame i is at i / kTartanAirFrameRateHz.
inline constexpr double kTartanAirFrameRateHz = 10.0;

std::unique_ptr<FrameSource> openTartanAir(const std::string& dir, float depth_scale = 1000.0f);
// Writes the first `frames` frames (-1 = all) of `src` into `dir` (created if needed), calling
// `progress(done, total)` after each frame. The export names no scenario: its NED world is not
// the scene's (nedFromSceneWorld), so a scene's exact labels would not line up with its poses.
void writeTartanAir(const FrameSource& src, const std::string& dir, int frames = -1,
                    const ExportProgress& progress = {});

// M: optical camera axes -> NED body axes (body = M * optical).
Eigen::Matrix3f nedBodyFromOptical();
// W: the scenario world (x, y, z up) -> the NED world written by writeTartanAir.
Eigen::Matrix3f nedFromSceneWorld();
// depth_scale stored in a sequence's gleanmer.json, or 0 if there is none.
float sequenceDepthScale(const std::string& dir);

}  // namespace gleanmer::scenarios
