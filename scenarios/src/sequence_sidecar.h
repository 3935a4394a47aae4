#pragma once
// gleanmer.json, written next to exported TUM/TartanAir sequences: what the layouts themselves
// cannot hold (intrinsics, depth scale, GMMap parameters, name, timestamps) and, for an export
// of a scenario, the scenario and a fingerprint of its scene.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/types.h"

namespace gleanmer::scenarios::detail {

// The scene an exported scenario had: enough to tell whether loading the scenario again gives
// the same geometry (its file, or a built-in, may have changed since the export).
struct SceneFingerprint {
  std::size_t primitives = 0;
  std::size_t ground_planes = 0;
  Eigen::Vector3f bounds_min = Eigen::Vector3f::Zero();
  Eigen::Vector3f bounds_max = Eigen::Vector3f::Zero();
  bool operator==(const SceneFingerprint&) const = default;
};

struct SequenceSidecar {
  std::string name;
  gmmap::CameraIntrinsics intrinsics;
  float depth_scale = 0.0f;
  gmmap::GmmapParams params;
  std::vector<double> timestamps_s;  // TartanAir only (may be empty)
  std::string scenario;              // as loadScenario takes it; "" = none (TUM only)
  SceneFingerprint scene;            // of `scenario`'s scene at export
};

inline constexpr const char* kSidecarName = "gleanmer.json";

void writeSidecar(const std::string& dir, const std::string& layout, const SequenceSidecar& s);
// Reads dir/gleanmer.json if it exists; `params` starts from `default_params`.
std::optional<SequenceSidecar> readSidecar(const std::string& dir, const std::string& layout,
                                           const gmmap::GmmapParams& default_params);

}  // namespace gleanmer::scenarios::detail
