#pragma once
// A small deterministic FrameSource for tests: `frames` frames of width x height with a depth
// pattern that depends on (frame, row, column), zeros (no return) on a diagonal, and a pose that
// moves along x. No rendering: the tests control every pixel.
#include <string>

#include "gleanmer/io/frame_source.h"

namespace gleanmer::testing {

class SyntheticSource : public io::FrameSource {
 public:
  SyntheticSource(int width, int height, int frames, float scale = 5000.0f)
      : frames_(frames), scale_(scale) {
    k_.width = width;
    k_.height = height;
    k_.fx = 100.0f;
    k_.fy = 110.0f;
    k_.cx = static_cast<float>(width) / 2.0f - 0.5f;
    k_.cy = static_cast<float>(height) / 2.0f - 0.5f;
    params_.max_depth = 6.0f;
  }
  std::string name() const override { return "synthetic"; }
  const gmmap::CameraIntrinsics& intrinsics() const override { return k_; }
  const gmmap::GmmapParams& params() const override { return params_; }
  int frameCount() const override { return frames_; }
  io::Frame frame(int index) const override {
    io::Frame f;
    f.index = index;
    f.depth.width = k_.width;
    f.depth.height = k_.height;
    f.depth.scale = scale_;
    f.depth.units.resize(static_cast<std::size_t>(k_.width) * k_.height);
    for (int v = 0; v < k_.height; ++v) {
      for (int u = 0; u < k_.width; ++u) {
        // 0.2 m .. 8.2 m: some pixels beyond max_depth (6 m), zeros on a diagonal.
        const unsigned units = (u == v) ? 0u : 1000u + 701u * u + 1301u * v + 1009u * index;
        f.depth.units[static_cast<std::size_t>(v) * k_.width + u] =
            static_cast<std::uint16_t>(units % 41000u);
      }
    }
    f.pose.translation = Eigen::Vector3f(0.1f * static_cast<float>(index), 0.0f, 0.0f);
    return f;
  }

 private:
  gmmap::CameraIntrinsics k_;
  gmmap::GmmapParams params_;
  int frames_;
  float scale_;
};

}  // namespace gleanmer::testing
