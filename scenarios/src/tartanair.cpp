#include "gleanmer/scenarios/tartanair.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/npy_io.h"
#include "recorded_sequence.h"
#include "sequence_sidecar.h"
#include "text_io.h"

namespace gleanmer::scenarios {
namespace {

namespace fs = std::filesystem;

std::string depthFileName(int i) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%06d_left_depth.npy", i);
  return buf;
}

class TartanAirSequence : public detail::RecordedSequence {
 public:
  TartanAirSequence(std::string name, std::string dir, gmmap::CameraIntrinsics k, float scale,
                    gmmap::GmmapParams params, std::vector<gmmap::Pose> poses,
                    std::vector<double> timestamps)
      : RecordedSequence("TartanAir", std::move(name), k, scale, params),
        dir_(std::move(dir)),
        poses_(std::move(poses)),
        timestamps_(std::move(timestamps)) {}

  int frameCount() const override { return static_cast<int>(poses_.size()); }

  Frame frame(int index) const override {
    checkFrameIndex(index);
    const std::string path = (fs::path(dir_) / "depth_left" / depthFileName(index)).string();
    int rows = 0, cols = 0;
    const std::vector<float> m = readNpyFloat32(path, rows, cols);
    if (rows != k_.height || cols != k_.width) {
      throw InputError(path + ": depth array is " + std::to_string(rows) + "x" +
                       std::to_string(cols) + " (rows x cols), expected " +
                       std::to_string(k_.height) + "x" + std::to_string(k_.width));
    }
    Frame f;
    f.index = index;
    f.timestamp_s = timestamps_[static_cast<std::size_t>(index)];
    f.pose = poses_[static_cast<std::size_t>(index)];
    f.depth.width = cols;
    f.depth.height = rows;
    f.depth.scale = scale_;
    f.depth.units.assign(m.size(), 0);
    const float max_m = 65535.5f / scale_;
    for (std::size_t p = 0; p < m.size(); ++p) {
      const float d = m[p];
      if (!std::isfinite(d) || d < 0.0f) {
        std::ostringstream s;
        s << path << ": pixel (u=" << p % static_cast<std::size_t>(cols)
          << ", v=" << p / static_cast<std::size_t>(cols) << "): invalid depth " << d
          << " (expected finite and >= 0 m)";
        throw InputError(s.str());
      }
      // 0 stays "no return"; beyond the 16-bit range (TartanAir's sky) is no return as well.
      f.depth.units[p] = d >= max_m
                             ? std::uint16_t{0}
                             : static_cast<std::uint16_t>(static_cast<int>(d * scale_ + 0.5f));
    }
    return f;
  }

 private:
  std::string dir_;
  std::vector<gmmap::Pose> poses_;
  std::vector<double> timestamps_;
};

}  // namespace

Eigen::Matrix3f nedBodyFromOptical() {
  Eigen::Matrix3f m;
  m << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return m;
}

Eigen::Matrix3f nedFromSceneWorld() {
  Eigen::Matrix3f w;
  w << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return w;
}

float sequenceDepthScale(const std::string& dir) {
  const auto s = detail::readSidecar(dir, "tartanair", gmmap::presetByName("soulcity"));
  return s ? s->depth_scale : 0.0f;
}

std::unique_ptr<FrameSource> openTartanAir(const std::string& dir, float depth_scale) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a directory (TartanAir sequence)");
  if (!(depth_scale > 0.0f) || !std::isfinite(depth_scale) || depth_scale > 65535.0f) {
    throw InputError(dir + ": depth scale must be in (0, 65535] units per metre, got " +
                     std::to_string(depth_scale));
  }
  const auto sidecar = detail::readSidecar(dir, "tartanair", gmmap::presetByName("soulcity"));
  gmmap::CameraIntrinsics k;
  k.fx = k.fy = 320.0f;
  k.cx = 320.0f;
  k.cy = 240.0f;
  gmmap::GmmapParams params = gmmap::presetByName("soulcity");
  std::string name = detail::folderName(dir);
  if (sidecar) {
    k = sidecar->intrinsics;
    params = sidecar->params;
    if (!sidecar->name.empty()) name = sidecar->name;
  }

  const std::string pose_path = (fs::path(dir) / "pose_left.txt").string();
  const Eigen::Matrix3f m = nedBodyFromOptical();
  std::vector<gmmap::Pose> poses;
  std::vector<double> v;
  std::string bad;
  detail::forEachDataLine(pose_path, [&](const std::string& line, const std::string& where) {
    if (!detail::parseNumbers(line, v, bad)) {
      throw InputError(where + ": '" + bad + "' is not a number (expected 'tx ty tz qx qy qz qw')");
    }
    if (v.size() != 7) {
      throw InputError(where + ": expected 7 numbers 'tx ty tz qx qy qz qw', got " +
                       std::to_string(v.size()));
    }
    gmmap::Pose p = detail::poseFromValues(v, 0, where);  // rotation: NED camera to world
    const Eigen::Matrix3f r_ned = p.rotation;
    p.rotation = r_ned * m;
    poses.push_back(p);
  });
  if (poses.empty()) throw InputError(pose_path + ": no poses");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::string path =
        (fs::path(dir) / "depth_left" / depthFileName(static_cast<int>(i))).string();
    if (!fs::is_regular_file(path, ec)) {
      throw InputError(path + ": no such file (pose_left.txt has " + std::to_string(poses.size()) +
                       " poses)");
    }
  }
  std::vector<double> ts;
  if (sidecar && !sidecar->timestamps_s.empty()) {
    if (sidecar->timestamps_s.size() != poses.size()) {
      throw InputError((fs::path(dir) / detail::kSidecarName).string() + ": timestamps_s has " +
                       std::to_string(sidecar->timestamps_s.size()) + " entries, pose_left.txt " +
                       std::to_string(poses.size()) + " poses");
    }
    ts = sidecar->timestamps_s;
  } else {
    for (std::size_t i = 0; i < poses.size(); ++i) {
      ts.push_back(static_cast<double>(i) / kTartanAirFrameRateHz);
    }
  }
  spdlog::debug("TartanAir {}: {} frames, {}x{}, scale {}", dir, poses.size(), k.width, k.height,
                depth_scale);
  return std::make_unique<TartanAirSequence>(name, dir, k, depth_scale, params, std::move(poses),
                                             std::move(ts));
}

void writeTartanAir(const FrameSource& src, const std::string& dir, int frames,
                    const ExportProgress& progress) {
  const int n = frames < 0 ? src.frameCount() : std::min(frames, src.frameCount());
  detail::makeDirectories((fs::path(dir) / "depth_left").string());
  const Eigen::Matrix3f w = nedFromSceneWorld();
  const Eigen::Matrix3f mt = nedBodyFromOptical().transpose();
  std::string poses;
  std::vector<double> ts;
  float scale = 0.0f;
  for (int i = 0; i < n; ++i) {
    const Frame f = src.frame(i);
    if (i == 0) scale = f.depth.scale;
    std::vector<float> metres(f.depth.units.size());
    for (std::size_t p = 0; p < metres.size(); ++p) {
      metres[p] = static_cast<float>(f.depth.units[p]) / f.depth.scale;  // 0 stays 0
    }
    writeNpyFloat32((fs::path(dir) / "depth_left" / depthFileName(i)).string(), f.depth.height,
                    f.depth.width, metres);
    const Eigen::Matrix3f r = w * f.pose.rotation * mt;
    const Eigen::Vector3f t = w * f.pose.translation;
    const Eigen::Quaternionf q = detail::printedQuaternion(r);
    char line[256];
    std::snprintf(
        line, sizeof line, "%.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", static_cast<double>(t.x()),
        static_cast<double>(t.y()), static_cast<double>(t.z()), static_cast<double>(q.x()),
        static_cast<double>(q.y()), static_cast<double>(q.z()), static_cast<double>(q.w()));
    poses += line;
    ts.push_back(f.timestamp_s);
    if (progress) progress(i + 1, n);
  }
  detail::writeTextFile((fs::path(dir) / "pose_left.txt").string(), poses);
  detail::SequenceSidecar s;
  s.name = src.name();
  s.intrinsics = src.intrinsics();
  s.depth_scale = n > 0 ? scale : 1000.0f;
  s.params = src.params();
  s.timestamps_s = ts;
  detail::writeSidecar(dir, "tartanair", s);
}

}  // namespace gleanmer::scenarios
