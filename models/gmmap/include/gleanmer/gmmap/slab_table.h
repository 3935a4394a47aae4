#pragma once
// Depth partition into free-space slabs ("virtual planes", docs/gmmap.md section 1). Computed once
// per camera and parameter set; it bounds segment and cluster extents (SS, SF) and defines the
// slabs of the free-space Gaussians.

#include <vector>

#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/types.h"

namespace gleanmer::gmmap {

class SlabTable {
 public:
  SlabTable() = default;
  // The reference rule: first slab d0 thick, then k * depth clamped below at d0, and d_max for
  // every slab once the thickness first exceeds d_max; stop when the cumulative depth reaches
  // max_depth. k = 0.5 * min(frustum width, frustum height at max_depth) / max_depth.
  SlabTable(const CameraIntrinsics& k, const GmmapParams& p);

  int size() const { return static_cast<int>(len_.size()); }
  // The number of cumulative bounds strictly below z: slab i covers (cum[i-1], cum[i]].
  int depthIndex(float z) const;
  float length(int i) const { return len_[static_cast<std::size_t>(i)]; }
  float upper(int i) const { return cum_[static_cast<std::size_t>(i)]; }
  // The reference's determineDepthBounds: near = cum[i] - len[i] (not cum[i-1]), far = cum[i].
  float nearBound(int i) const { return near_[static_cast<std::size_t>(i)]; }
  float farBound(int i) const { return cum_[static_cast<std::size_t>(i)]; }
  float slope() const { return slope_; }
  const std::vector<float>& lengths() const { return len_; }
  const std::vector<float>& upperBounds() const { return cum_; }

 private:
  std::vector<float> len_;
  std::vector<float> cum_;
  std::vector<float> near_;
  float slope_ = 0.0f;
};

}  // namespace gleanmer::gmmap
