#pragma once
// What the TUM RGB-D and TartanAir readers and writers share: the FrameSource base of a recorded
// sequence (name, intrinsics, depth scale, parameters, the frame-index check), the loop over a
// text file's data lines, the "tx ty tz qx qy qz qw" pose with its unit-quaternion check and the
// quaternion the writers print.

#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/types.h"
#include "gleanmer/scenarios/frame_source.h"
#include "text_io.h"

namespace gleanmer::scenarios {
class Scenario;
}

namespace gleanmer::scenarios::detail {

// How far from 1 a pose quaternion's norm may be.
inline constexpr double kQuaternionTolerance = 1e-3;
// The largest pose translation component, in metres (as scenario coordinates): beyond it float
// positions lose the map's resolution and the result is garbage, not a map.
inline constexpr double kMaxPoseTranslation = 1e6;

class RecordedSequence : public FrameSource {
 public:
  // `layout` names the sequence in errors ("TUM", "TartanAir").
  RecordedSequence(const char* layout, std::string name, gmmap::CameraIntrinsics k, float scale,
                   gmmap::GmmapParams params);

  std::string name() const override { return name_; }
  const gmmap::CameraIntrinsics& intrinsics() const override { return k_; }
  const gmmap::GmmapParams& params() const override { return params_; }
  // The exact ground truth of an export of a scenario (setGroundTruth), else nullptr.
  const Scene* scene() const override;
  void setGroundTruth(std::shared_ptr<const Scenario> scenario) {
    ground_truth_ = std::move(scenario);
  }

 protected:
  // std::out_of_range "<layout> sequence '<name>': frame <index> out of range [0, <count>)"
  // unless 0 <= index < frameCount().
  void checkFrameIndex(int index) const;

  const char* layout_;
  std::string name_;
  gmmap::CameraIntrinsics k_;
  float scale_;
  gmmap::GmmapParams params_;
  std::shared_ptr<const Scenario> ground_truth_;
};

// The sequence's name when its gleanmer.json gives none: the folder's name.
std::string folderName(const std::string& dir);

// Calls fn(line, where) for each line of the text file `path` that is neither blank nor a '#'
// comment, in order: `line` trimmed, `where` "<path>:<line number>".
template <class Fn>
void forEachDataLine(const std::string& path, Fn&& fn) {
  const auto lines = splitLines(readTextFile(path));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string line = trim(lines[i]);
    if (line.empty() || line[0] == '#') continue;
    fn(line, path + ":" + std::to_string(i + 1));
  }
}

// Camera-to-world pose from "tx ty tz qx qy qz qw" (v[offset..offset+6]); InputError at `where`
// ("file:line") for a non-finite value, a translation component beyond kMaxPoseTranslation or a
// quaternion that is not unit within kQuaternionTolerance (it is normalised).
gmmap::Pose poseFromValues(const std::vector<double>& v, std::size_t offset,
                           const std::string& where);

// The unit quaternion of rotation `r` with w >= 0, as the writers print it.
Eigen::Quaternionf printedQuaternion(const Eigen::Matrix3f& r);

}  // namespace gleanmer::scenarios::detail
