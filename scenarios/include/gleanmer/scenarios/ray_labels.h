#pragma once
// GMMap's ray-sampled accuracy labels (docs/gmmap.md section 9, the reference code's
// evaluateOccupancyAccuracyAndVarianceRay): for each pixel with valid depth d (0 < d <=
// max_depth), back-project the endpoint p; with L = |p - camera| and n = ceil(L / spacing),
// samples camera + i * spacing * (p - camera) / L for i = 1 .. n-1 are free and the endpoint p
// itself is occupied. Here only pixels on a `pixel_stride` grid (u, v multiples of the stride)
// are used, to bound the number of labels.

#include <Eigen/Core>
#include <vector>

#include "gleanmer/gmmap/types.h"
#include "gleanmer/scenarios/frame_source.h"

namespace gleanmer::scenarios {

struct LabelledPoint {
  Eigen::Vector3f p;  // world
  bool occupied;
};

std::vector<LabelledPoint> sampleRayLabels(const Frame& frame, const gmmap::CameraIntrinsics& k,
                                           float max_depth, int pixel_stride, float spacing = 0.1f);

}  // namespace gleanmer::scenarios
