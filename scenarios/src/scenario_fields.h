#pragma once
// Field readers of the scenario file format (docs/scenarios.md) shared by its parser: limits,
// points, sizes, orientations and the similarity transform that places template content.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "json_reader.h"

namespace gleanmer::scenarios::detail {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kCoord = 1e6;     // m, limit on any coordinate
inline constexpr double kMaxSize = 1e5;   // m, limit on any size
inline constexpr double kMinSize = 1e-4;  // m, smallest primitive dimension

inline float deg(double d) {
  return static_cast<float>(d * kPi / 180.0);
}

inline Eigen::Matrix3f yawPitchRoll(float yaw, float pitch, float roll) {
  return (Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()) *
          Eigen::AngleAxisf(pitch, Eigen::Vector3f::UnitY()) *
          Eigen::AngleAxisf(roll, Eigen::Vector3f::UnitX()))
      .toRotationMatrix();
}

// A unit quaternion [qx, qy, qz, qw]; norms off by more than 1e-3 are an error.
inline Eigen::Quaternionf unitQuaternion(const JsonObject& o, const std::string& key) {
  const auto q = o.numbers(key, 4, 4);
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::fabs(n - 1.0) > 1e-3) {
    o.fail(key, "quaternion [qx, qy, qz, qw] must have norm 1, got " + std::to_string(n));
  }
  return Eigen::Quaterniond(q[3] / n, q[0] / n, q[1] / n, q[2] / n).cast<float>();
}

// Optional orientation of a primitive: yaw/pitch/roll in degrees or a quaternion.
inline Eigen::Matrix3f parseRotation(const JsonObject& o) {
  const bool euler = o.has("yaw_deg") || o.has("pitch_deg") || o.has("roll_deg");
  if (o.has("quaternion")) {
    if (euler) o.fail("quaternion", "give either a quaternion or yaw/pitch/roll, not both");
    return unitQuaternion(o, "quaternion").toRotationMatrix();
  }
  if (!euler) return Eigen::Matrix3f::Identity();
  return yawPitchRoll(deg(o.number("yaw_deg", -3600, 3600, 0.0)),
                      deg(o.number("pitch_deg", -3600, 3600, 0.0)),
                      deg(o.number("roll_deg", -3600, 3600, 0.0)));
}

inline Eigen::Vector3f point(const JsonObject& o, const std::string& key) {
  const Eigen::Vector3f p = o.vec3(key);
  if (static_cast<double>(p.cwiseAbs().maxCoeff()) > kCoord) o.fail(key, "coordinate beyond 1e6 m");
  return p;
}

inline float size(const JsonObject& o, const std::string& key) {
  return static_cast<float>(o.number(key, kMinSize, kMaxSize));
}

inline Eigen::Vector3f sizes(const JsonObject& o, const std::string& key) {
  const Eigen::Vector3f s = o.vec3(key);
  if (static_cast<double>(s.minCoeff()) < kMinSize ||
      static_cast<double>(s.maxCoeff()) > kMaxSize) {
    o.fail(key, "every size must be in [1e-4, 1e5] m");
  }
  return s;
}

// Similarity transform p -> t + s R p applied to template content.
struct Placement {
  Eigen::Matrix3f rot = Eigen::Matrix3f::Identity();
  Eigen::Vector3f t = Eigen::Vector3f::Zero();
  float scale = 1.0f;

  Placement then(const Placement& inner) const {
    Placement p;
    p.rot = rot * inner.rot;
    p.t = t + scale * (rot * inner.t);
    p.scale = scale * inner.scale;
    return p;
  }
  Eigen::Vector3f apply(const Eigen::Vector3f& x) const { return t + scale * (rot * x); }
};

// {"comment": "..."} alone documents a list of objects and adds nothing.
inline bool isCommentOnly(const JsonObject& o) {
  if (o.has("type") || !o.has("comment")) return false;
  o.string("comment");
  o.finish();  // any other key is an error
  return true;
}

}  // namespace gleanmer::scenarios::detail
