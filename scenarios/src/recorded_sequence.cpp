#include "recorded_sequence.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/scenario.h"

namespace gleanmer::scenarios::detail {

RecordedSequence::RecordedSequence(const char* layout, std::string name, gmmap::CameraIntrinsics k,
                                   float scale, gmmap::GmmapParams params)
    : layout_(layout), name_(std::move(name)), k_(k), scale_(scale), params_(params) {}

const Scene* RecordedSequence::scene() const {
  return ground_truth_ ? ground_truth_->scene() : nullptr;
}

void RecordedSequence::checkFrameIndex(int index) const {
  if (index < 0 || index >= frameCount()) {
    throw std::out_of_range(std::string(layout_) + " sequence '" + name_ + "': frame " +
                            std::to_string(index) + " out of range [0, " +
                            std::to_string(frameCount()) + ")");
  }
}

std::string folderName(const std::string& dir) {
  namespace fs = std::filesystem;
  std::string name = fs::path(dir).filename().string();
  if (name.empty()) name = fs::path(dir).parent_path().filename().string();
  return name;
}

gmmap::Pose poseFromValues(const std::vector<double>& v, std::size_t offset,
                           const std::string& where) {
  for (std::size_t i = offset; i < offset + 7; ++i) {
    if (!std::isfinite(v[i])) throw InputError(where + ": non-finite pose value");
  }
  for (std::size_t i = offset; i < offset + 3; ++i) {
    if (std::fabs(v[i]) > kMaxPoseTranslation) {
      std::ostringstream s;
      s << where << ": translation "
        << "xyz"[i - offset] << " = " << v[i] << " m is beyond " << kMaxPoseTranslation << " m";
      throw InputError(s.str());
    }
  }
  const double qx = v[offset + 3], qy = v[offset + 4], qz = v[offset + 5], qw = v[offset + 6];
  const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (std::fabs(n - 1.0) > kQuaternionTolerance) {
    std::ostringstream s;
    s << where << ": quaternion (qx qy qz qw) has norm " << n << ", expected 1 (tolerance "
      << kQuaternionTolerance << ")";
    throw InputError(s.str());
  }
  gmmap::Pose p;
  p.rotation = Eigen::Quaterniond(qw / n, qx / n, qy / n, qz / n).toRotationMatrix().cast<float>();
  p.translation = Eigen::Vector3d(v[offset], v[offset + 1], v[offset + 2]).cast<float>();
  return p;
}

Eigen::Quaternionf printedQuaternion(const Eigen::Matrix3f& r) {
  Eigen::Quaternionf q(r);
  q.normalize();
  if (q.w() < 0.0f) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace gleanmer::scenarios::detail
