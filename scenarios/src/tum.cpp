#include "gleanmer/scenarios/tum.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/depth_colormap.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/png_io.h"
#include "gleanmer/scenarios/scenario.h"
#include "recorded_sequence.h"
#include "sequence_sidecar.h"
#include "text_io.h"

namespace gleanmer::scenarios {
namespace {

namespace fs = std::filesystem;

struct TumFrame {
  double timestamp = 0.0;
  std::string depth_path;
  gmmap::Pose pose;
};

struct StampedPose {
  double t;
  gmmap::Pose pose;
};

class TumSequence : public detail::RecordedSequence {
 public:
  TumSequence(std::string name, gmmap::CameraIntrinsics k, float scale, gmmap::GmmapParams params,
              std::vector<TumFrame> frames)
      : RecordedSequence("TUM", std::move(name), k, scale, params), frames_(std::move(frames)) {}

  int frameCount() const override { return static_cast<int>(frames_.size()); }

  Frame frame(int index) const override {
    checkFrameIndex(index);
    const TumFrame& t = frames_[static_cast<std::size_t>(index)];
    Frame f;
    f.index = index;
    f.timestamp_s = t.timestamp;
    f.pose = t.pose;
    int w = 0, h = 0;
    f.depth.units = readPng16(t.depth_path, w, h);
    if (w != k_.width || h != k_.height) {
      throw InputError(t.depth_path + ": image is " + std::to_string(w) + "x" + std::to_string(h) +
                       ", expected " + std::to_string(k_.width) + "x" + std::to_string(k_.height));
    }
    f.depth.width = w;
    f.depth.height = h;
    f.depth.scale = scale_;
    return f;
  }

 private:
  std::vector<TumFrame> frames_;
};

std::vector<StampedPose> readGroundTruth(const std::string& path) {
  std::vector<StampedPose> poses;
  std::vector<double> v;
  std::string bad;
  detail::forEachDataLine(path, [&](const std::string& line, const std::string& where) {
    if (!detail::parseNumbers(line, v, bad)) {
      throw InputError(where + ": '" + bad +
                       "' is not a number (expected 'timestamp tx ty tz qx qy qz qw')");
    }
    if (v.size() != 8) {
      throw InputError(where + ": expected 8 numbers 'timestamp tx ty tz qx qy qz qw', got " +
                       std::to_string(v.size()));
    }
    if (!std::isfinite(v[0])) throw InputError(where + ": non-finite timestamp");
    poses.push_back({v[0], detail::poseFromValues(v, 1, where)});
  });
  if (poses.empty()) throw InputError(path + ": no poses");
  std::stable_sort(poses.begin(), poses.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  return poses;
}

detail::SceneFingerprint fingerprintOf(const Scene& scene) {
  detail::SceneFingerprint f;
  f.primitives = scene.primitiveCount();
  f.ground_planes = scene.planeCount();
  f.bounds_min = scene.bounds().min();
  f.bounds_max = scene.bounds().max();
  return f;
}

// The scenario gleanmer.json names, if it loads and its scene is still the exported one (a
// warning otherwise: the sequence is then read without exact ground truth).
std::shared_ptr<const Scenario> groundTruthScenario(const std::string& dir,
                                                    const detail::SequenceSidecar& s) {
  std::unique_ptr<Scenario> sc;
  try {
    sc = loadScenario(s.scenario);
  } catch (const InputError& e) {
    spdlog::warn(
        "TUM {}: gleanmer.json names scenario '{}', which does not load ({}): no exact "
        "ground truth",
        dir, s.scenario, e.what());
    return nullptr;
  }
  if (!(fingerprintOf(*sc->scene()) == s.scene)) {
    spdlog::warn(
        "TUM {}: the scene of scenario '{}' is no longer the exported one ({} primitives "
        "now, {} at export, or other bounds): no exact ground truth",
        dir, s.scenario, sc->scene()->primitiveCount(), s.scene.primitives);
    return nullptr;
  }
  return sc;
}

std::string formatTime(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  return buf;
}

}  // namespace

std::unique_ptr<FrameSource> openTum(const std::string& dir, float max_dt_s) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a directory (TUM sequence)");
  const auto sidecar = detail::readSidecar(dir, "tum", gmmap::presetByName("tum"));
  gmmap::CameraIntrinsics k;  // the TUM defaults (types.h): 640x480, 525, 319.5, 239.5
  float scale = 5000.0f;
  gmmap::GmmapParams params = gmmap::presetByName("tum");
  std::string name = detail::folderName(dir);
  if (sidecar) {
    k = sidecar->intrinsics;
    scale = sidecar->depth_scale;
    params = sidecar->params;
    if (!sidecar->name.empty()) name = sidecar->name;
  }

  const std::vector<StampedPose> gt = readGroundTruth((fs::path(dir) / "groundtruth.txt").string());

  const std::string depth_list = (fs::path(dir) / "depth.txt").string();
  std::vector<TumFrame> frames;
  int listed = 0;
  double previous_t = 0.0;
  std::string previous_where;  // empty before the first frame
  detail::forEachDataLine(depth_list, [&](const std::string& line, const std::string& where) {
    std::istringstream ss(line);
    std::string ts, file, extra;
    ss >> ts >> file;
    if (file.empty() || (ss >> extra)) {
      throw InputError(where + ": expected 'timestamp filename', got '" + line + "'");
    }
    std::vector<double> v;
    std::string bad;
    if (!detail::parseNumbers(ts, v, bad) || v.size() != 1 || !std::isfinite(v[0])) {
      throw InputError(where + ": '" + ts + "' is not a timestamp");
    }
    // Frames are streamed in list order: a duplicate or reversed timestamp is a broken list.
    if (!previous_where.empty() && !(v[0] > previous_t)) {
      throw InputError(where + ": timestamp " + ts + " is not after " + formatTime(previous_t) +
                       " at " + previous_where + " (depth timestamps must increase strictly)");
    }
    previous_t = v[0];
    previous_where = "line " + where.substr(where.rfind(':') + 1);
    const std::string path = (fs::path(dir) / file).string();
    if (!fs::is_regular_file(path, ec)) {
      throw InputError(where + ": " + path + ": no such file");
    }
    ++listed;
    // Nearest ground-truth timestamp.
    const double t = v[0];
    auto it = std::lower_bound(gt.begin(), gt.end(), t,
                               [](const StampedPose& p, double x) { return p.t < x; });
    const StampedPose* best = nullptr;
    if (it != gt.end()) best = &*it;
    if (it != gt.begin()) {
      const StampedPose* prev = &*(it - 1);
      if (!best || std::fabs(prev->t - t) <= std::fabs(best->t - t)) best = prev;
    }
    if (!best || std::fabs(best->t - t) > static_cast<double>(max_dt_s)) return;
    frames.push_back({t, path, best->pose});
  });
  if (listed == 0) throw InputError(depth_list + ": no depth frames listed");
  if (frames.empty()) {
    throw InputError(dir + ": none of the " + std::to_string(listed) +
                     " depth frames has a ground-truth pose within " + std::to_string(max_dt_s) +
                     " s");
  }
  if (static_cast<int>(frames.size()) < listed) {
    spdlog::warn("TUM {}: {} of {} depth frames have no ground-truth pose within {} s; skipped",
                 dir, listed - static_cast<int>(frames.size()), listed, max_dt_s);
  }
  spdlog::debug("TUM {}: {} frames, {}x{}, scale {}", dir, frames.size(), k.width, k.height, scale);
  auto seq = std::make_unique<TumSequence>(name, k, scale, params, std::move(frames));
  if (sidecar && !sidecar->scenario.empty())
    seq->setGroundTruth(groundTruthScenario(dir, *sidecar));
  return seq;
}

std::string tumSequenceScenario(const std::string& dir) {
  const auto sidecar = detail::readSidecar(dir, "tum", gmmap::presetByName("tum"));
  return sidecar ? sidecar->scenario : std::string();
}

void writeTum(const FrameSource& src, const std::string& dir, int frames,
              const ExportProgress& progress) {
  const int n = frames < 0 ? src.frameCount() : std::min(frames, src.frameCount());
  detail::makeDirectories((fs::path(dir) / "depth").string());
  detail::makeDirectories((fs::path(dir) / "rgb").string());
  const std::string written_by = "# file: '" + src.name() + "' (written by gleanmer-scene)\n";
  std::string depth_txt = "# depth maps\n" + written_by + "# timestamp filename\n";
  std::string rgb_txt = "# color images\n" + written_by + "# timestamp filename\n";
  std::string gt_txt =
      "# ground truth trajectory\n" + written_by + "# timestamp tx ty tz qx qy qz qw\n";
  std::string assoc_txt;  // associate.py prints no header
  // The colour images are the depth colour map up to the first frame's farthest depth (as
  // gleanmer-scene render's preview), the same scale for every frame.
  float colour_range = 0.5f;
  float scale = 0.0f;
  for (int i = 0; i < n; ++i) {
    const Frame f = src.frame(i);
    if (i == 0) {
      scale = f.depth.scale;
      const auto far = std::max_element(f.depth.units.begin(), f.depth.units.end());
      if (far != f.depth.units.end() && scale > 0.0f)
        colour_range = std::max(colour_range, static_cast<float>(*far) / scale);
    }
    const std::string ts = formatTime(f.timestamp_s);
    const std::string rel = "depth/" + ts + ".png";
    const std::string rgb_rel = "rgb/" + ts + ".png";
    writePng16((fs::path(dir) / rel).string(), f.depth.width, f.depth.height, f.depth.units);
    writePngRgb8((fs::path(dir) / rgb_rel).string(), f.depth.width, f.depth.height,
                 colourMapDepth(f.depth, colour_range));
    depth_txt += ts + " " + rel + "\n";
    rgb_txt += ts + " " + rgb_rel + "\n";
    assoc_txt += ts + " " + rgb_rel + " " + ts + " " + rel + "\n";
    const Eigen::Quaternionf q = detail::printedQuaternion(f.pose.rotation);
    char line[256];
    std::snprintf(
        line, sizeof line, "%s %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", ts.c_str(),
        static_cast<double>(f.pose.translation.x()), static_cast<double>(f.pose.translation.y()),
        static_cast<double>(f.pose.translation.z()), static_cast<double>(q.x()),
        static_cast<double>(q.y()), static_cast<double>(q.z()), static_cast<double>(q.w()));
    gt_txt += line;
    if (progress) progress(i + 1, n);
  }
  detail::writeTextFile((fs::path(dir) / "depth.txt").string(), depth_txt);
  detail::writeTextFile((fs::path(dir) / "rgb.txt").string(), rgb_txt);
  detail::writeTextFile((fs::path(dir) / "associations.txt").string(), assoc_txt);
  detail::writeTextFile((fs::path(dir) / "groundtruth.txt").string(), gt_txt);
  detail::SequenceSidecar s;
  s.name = src.name();
  s.intrinsics = src.intrinsics();
  s.depth_scale = n > 0 ? scale : 5000.0f;
  s.params = src.params();
  if (const auto* sc = dynamic_cast<const Scenario*>(&src.innermost())) {
    s.scenario = scenarioLoadName(*sc);
    if (!s.scenario.empty()) s.scene = fingerprintOf(*sc->scene());
  }
  detail::writeSidecar(dir, "tum", s);
}

}  // namespace gleanmer::scenarios
