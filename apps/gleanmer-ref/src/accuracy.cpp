#include "accuracy.h"

#include <cmath>

#include "gleanmer/scenarios/ray_labels.h"
#include "gleanmer/scenarios/scene.h"

namespace gleanmer::ref {

namespace gm = gleanmer::gmmap;

std::vector<int> evaluationFrames(int frame_count, int wanted) {
  std::vector<int> f;
  if (frame_count <= 0 || wanted <= 0) return f;
  if (wanted >= frame_count) {
    for (int i = 0; i < frame_count; ++i)
      f.push_back(i);
    return f;
  }
  // Evenly spaced, including the first and the last frame.
  for (int i = 0; i < wanted; ++i) {
    const int idx =
        wanted == 1
            ? frame_count - 1
            : static_cast<int>((static_cast<long long>(i) * (frame_count - 1)) / (wanted - 1));
    if (f.empty() || f.back() != idx) f.push_back(idx);
  }
  return f;
}

LabelSet rayLabels(const scenarios::FrameSource& src, const std::vector<int>& frames,
                   const AccuracyOptions& o) {
  LabelSet set;
  for (int i : frames) {
    const scenarios::Frame f = src.frame(i);
    for (const auto& lp : scenarios::sampleRayLabels(f, src.intrinsics(), src.params().max_depth,
                                                     o.pixel_stride, o.spacing_m)) {
      set.add({lp.p.x(), lp.p.y(), lp.p.z()}, lp.occupied);
    }
  }
  return set;
}

LabelSet exactLabels(const scenarios::FrameSource& src, const std::vector<int>& frames,
                     const AccuracyOptions& o) {
  LabelSet set;
  const scenarios::Scene* scene = src.scene();
  if (!scene) return set;
  const gm::CameraIntrinsics& k = src.intrinsics();
  const float max_depth = src.params().max_depth;
  for (int i : frames) {
    const scenarios::Frame f = src.frame(i);
    const Eigen::Vector3f origin = f.pose.translation;
    for (int v = 0; v < k.height; v += o.pixel_stride) {
      for (int u = 0; u < k.width; u += o.pixel_stride) {
        const Eigen::Vector3f ray_c((static_cast<float>(u) - k.cx) / k.fx,
                                    (static_cast<float>(v) - k.cy) / k.fy, 1.0f);
        const Eigen::Vector3f dir = (f.pose.rotation * ray_c).normalized();
        // The sensor's max_depth bounds z; along the ray that is max_depth * |ray_c|.
        const float max_range = max_depth * ray_c.norm();
        const std::optional<float> hit = scene->castRay(origin, dir, max_range);
        if (!hit || *hit <= 0.0f) continue;
        const float t = *hit;
        for (int s = 1; static_cast<float>(s) * o.spacing_m < t; ++s) {
          const Eigen::Vector3f p = origin + (static_cast<float>(s) * o.spacing_m) * dir;
          if (scene->occupied(p)) break;  // numerically on or behind the surface
          set.add({p.x(), p.y(), p.z()}, false);
        }
        const Eigen::Vector3f surface = origin + t * dir;
        if (scene->occupied(surface)) set.add({surface.x(), surface.y(), surface.z()}, true);
      }
    }
  }
  return set;
}

AucResult evaluateAuc(gm::HostMap& map, const LabelSet& labels, int batch) {
  gm::HostRegressor reg(map);
  std::vector<gm::Occupancy> occ(labels.points.size());
  reg.queryAll(labels.points, batch, occ);
  std::vector<float> p(occ.size());
  for (std::size_t i = 0; i < occ.size(); ++i)
    p[i] = occ[i].occupancy;
  return scoreAuc(labels, p);
}

AucResult scoreAuc(const LabelSet& labels, std::span<const float> occupancy) {
  AucResult r;
  r.labels = labels.points.size();
  r.positives = labels.positives;
  if (labels.points.empty()) {
    r.auc = std::nan("");
    return r;
  }
  std::vector<gm::ScoredLabel> scored(labels.points.size());
  for (std::size_t i = 0; i < scored.size(); ++i)
    scored[i] = {occupancy[i], labels.occupied[i]};
  r.auc = gm::rocAuc(scored);
  return r;
}

}  // namespace gleanmer::ref
