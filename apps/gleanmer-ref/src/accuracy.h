#pragma once
// Map accuracy as ROC-AUC of the occupancy at labelled points (docs/gmmap.md "Accuracy"):
//   ray labels   GMMap's evaluation (docs/gmmap.md section 9): for pixels on a stride grid of the
//                evaluation frames, samples every 0.1 m along the measured ray are free, the
//                measured endpoint is occupied (scenarios::sampleRayLabels);
//   exact labels for synthetic scenes: the same pixels, but the ray is cast into the analytic
//                scene from the true pose: samples every 0.1 m before the true surface are free
//                (and checked free with Scene::occupied), the true surface point is occupied.

#include <cstddef>
#include <span>
#include <vector>

#include "gleanmer/gmmap/host.h"
#include "gleanmer/gmmap/roc_auc.h"
#include "gleanmer/scenarios/frame_source.h"

namespace gleanmer::ref {

struct LabelSet {
  std::vector<gmmap::Vec3> points;
  std::vector<bool> occupied;
  std::size_t positives = 0;
  void add(const gmmap::Vec3& p, bool occ) {
    points.push_back(p);
    occupied.push_back(occ);
    positives += occ ? 1 : 0;
  }
};

struct AccuracyOptions {
  int frames = 10;         // evaluation frames, evenly spaced over the sequence
  int pixel_stride = 8;    // pixels on a stride grid
  float spacing_m = 0.1f;  // sample spacing along a ray
};

// Frame indices used for evaluation.
std::vector<int> evaluationFrames(int frame_count, int wanted);

LabelSet rayLabels(const scenarios::FrameSource& src, const std::vector<int>& frames,
                   const AccuracyOptions& o);
// Empty if the source has no analytic scene.
LabelSet exactLabels(const scenarios::FrameSource& src, const std::vector<int>& frames,
                     const AccuracyOptions& o);

struct AucResult {
  double auc = 0.0;
  std::size_t labels = 0;
  std::size_t positives = 0;
};
AucResult evaluateAuc(gmmap::HostMap& map, const LabelSet& labels, int batch);
// The same score for any map: occupancy[i] is the map's answer at labels.points[i] (a baseline's).
AucResult scoreAuc(const LabelSet& labels, std::span<const float> occupancy);

}  // namespace gleanmer::ref
