#pragma once
// Free space (docs/gmmap.md section 1): free Gaussian bases, one per kept occupied cluster,
// either from the cluster's per-pixel ray sums (baseline GMMap) or from K representative rays
// sampled from the cluster's occupied Gaussian (Gleanmer's FGBG unit); then the slab free-space
// Gaussians built from the bases, slab by slab from the deepest to the camera, with greedy
// seed-based merging under the unscented Hellinger test.

#include <vector>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/gaussian.h"
#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/segment.h"
#include "gleanmer/gmmap/slab_table.h"

namespace gleanmer::gmmap {

// A free-space basis: the ray sums of one obstacle (or of a merged group) and its smallest slab.
struct FreeBasis {
  FreeBasisSums sums;
  int depth_idx = 0;
};

// Baseline: the sums accumulated per pixel by SS and SF.
FreeBasis freeBasisFromCluster(const Segment& cluster);

// Gleanmer: K representative rays from an occupied Gaussian in the camera frame (docs/gmmap.md,
// "Free bases from occupied Gaussians"). Endpoints (weights w_j, sum = N):
//   K = 1: the mean, weight N;
//   K = 6: mean +- sqrt(3) L e_i, weight N/6 each (reproduces mean and covariance);
//   K = 7: the mean and mean +- sqrt(3.5) L e_i, weight N/7 each (reproduces mean and covariance).
// Each endpoint q contributes the ray 0 -> q to the sums exactly as a pixel ray does, times its
// weight. Endpoints with q_z <= 0 are dropped (counted). The basis' slab index is
// depthIndex(mean_z - 2 sigma_z), the near end of the Gaussian's box.
FreeBasis freeBasisFromGaussian(const Gaussian& occupied_camera_frame, int k,
                                const SlabTable& slabs, FreeSpaceCounters& c);

// Closed-form moments (W, S, J) of a basis' rays inside slab `slab` (near, far bounds).
// slab == depth_idx: from the near plane to the ray endpoints; slab < depth_idx: the whole slab.
void slabMoments(const FreeBasis& b, int slab, float d_near, float d_far, float& w, Vec3& s,
                 Sym3& j);

class FreeSpaceBuilder {
 public:
  FreeSpaceBuilder(const GmmapParams& p, const SlabTable& slabs);

  // Starts a frame.
  void begin();
  // Adds the basis of the next kept cluster (in completion order).
  void addBasis(const FreeBasis& b);
  // Processes the deepest unprocessed slab (from the deepest slab that holds a basis down to 0),
  // appending its free Gaussians (camera frame, W >= num_pixels_t * min_gau_len) to `out`.
  // Returns false when every slab is done.
  bool processNextSlab(std::vector<Gaussian>& out, FreeSpaceCounters& c, HellingerCounters& h,
                       GaussianCounters& g);
  // All remaining slabs.
  void finish(std::vector<Gaussian>& out, FreeSpaceCounters& c, HellingerCounters& h,
              GaussianCounters& g);

 private:
  struct Work {
    FreeBasis basis;
    // Moments of the basis (or merged group) in the current slab.
    float w = 0.0f;
    Vec3 s;
    Sym3 j;
    Box3 box;
    bool valid = false;
  };
  void updateSlabMoments(Work& wk, int slab, float d_near, float d_far, FreeSpaceCounters& c) const;
  static void updateBox(Work& wk, float k);
  float hellingerFree(const Work& a, const Work& b, const Work& merged, HellingerCounters& h) const;

  GmmapParams p_;
  const SlabTable* slabs_;
  std::vector<Work> pool_;
  std::vector<std::vector<int>> buckets_;
  int min_depth_idx_ = 0;
  int next_slab_ = -1;
};

}  // namespace gleanmer::gmmap
