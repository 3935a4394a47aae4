#pragma once
// Camera trajectory: keyframe poses interpolated at a frame rate (position lerp, rotation
// slerp), plus an optional deterministic hand-held shake.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "gleanmer/gmmap/types.h"

namespace gleanmer::scenarios {

struct Keyframe {
  double t_s = 0.0;                                              // time from the first keyframe
  Eigen::Vector3f position = Eigen::Vector3f::Zero();            // camera centre, world
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();  // camera-to-world
};

// Small smooth pseudo-random motion added on top of the interpolated path: each axis is a sum of
// three sines (frequencies f, 2.3 f, 5.7 f; phases from the seed), amplitude in metres / degrees.
struct CameraShake {
  float position_m = 0.0f;
  float rotation_deg = 0.0f;
  float frequency_hz = 1.0f;
};

class Trajectory {
 public:
  Trajectory() = default;
  // Keyframe times must be strictly increasing; fps > 0.
  Trajectory(std::vector<Keyframe> keyframes, double fps, double start_time_s = 0.0,
             CameraShake shake = {}, std::uint64_t seed = 0);

  // Frames at t = i / fps for t in [t_first, t_last].
  int frameCount() const { return frames_; }
  double fps() const { return fps_; }
  double frameTime(int i) const;  // from the first keyframe, s
  double timestamp(int i) const { return start_time_s_ + frameTime(i); }
  gmmap::Pose poseAt(double t_s) const;  // interpolated, with shake
  gmmap::Pose framePose(int i) const { return poseAt(frameTime(i)); }
  const std::vector<Keyframe>& keyframes() const { return keys_; }
  const CameraShake& shake() const { return shake_; }

 private:
  std::vector<Keyframe> keys_;
  double fps_ = 30.0;
  double start_time_s_ = 0.0;
  CameraShake shake_;
  float phases_[18] = {};  // shake phases (rad): 6 axes (3 position, 3 rotation) x 3 sines
  int frames_ = 0;
};

// Camera-to-world rotation of a camera at `eye` looking at `target` with world up +z (camera
// x right, y down, z forward), then rolled by `roll_rad` about its optical axis.
Eigen::Quaternionf lookAtRotation(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                                  float roll_rad = 0.0f);
// Camera looking along heading `yaw_rad` (from +x towards +y) and elevation `pitch_rad` (up > 0).
Eigen::Quaternionf yawPitchRollRotation(float yaw_rad, float pitch_rad, float roll_rad);

}  // namespace gleanmer::scenarios
