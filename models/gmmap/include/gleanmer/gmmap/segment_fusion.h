#pragma once
// Stage 3: segment fusion (SF), one row at a time, in row order (docs/gmmap.md section 1): the
// segments of consecutive rows merge into occupied clusters.

#include <vector>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/segment.h"
#include "gleanmer/gmmap/slab_table.h"
#include "gleanmer/gmmap/types.h"

namespace gleanmer::gmmap {

class SegmentFusion {
 public:
  SegmentFusion(const CameraIntrinsics& k, const GmmapParams& p, const SlabTable& slabs);

  // Starts a frame (clears the incomplete clusters).
  void beginFrame();
  // Fuses the segments of the next row. Clusters completed by this row and kept (N >=
  // num_pixels_t or NumLines >= num_line_t) are appended to `completed` in list order. On the
  // last row every incomplete cluster is completed. The first row only seeds the list (as the
  // reference); if the first row is also the last, its clusters are completed too.
  void processRow(std::vector<Segment>& row_segments, bool last_row,
                  std::vector<Segment>& completed, SegmentFusionCounters& c);

  const std::vector<Segment>& incomplete() const { return incomplete_; }

  // The on-plane test (c) of a segment mean against a cluster.
  bool onPlane(const Vec3& m, const Segment& cluster, SegmentFusionCounters& c) const;
  // Merges segment `src` into cluster `dst` (reference mergeMetadataObs).
  static void merge(const Segment& src, Segment& dst);

 private:
  void complete(bool final_row, std::size_t k_before, std::vector<Segment>& completed,
                SegmentFusionCounters& c);

  GmmapParams p_;
  const SlabTable* slabs_;
  float f_;
  bool first_row_ = true;
  std::vector<Segment> incomplete_;
};

}  // namespace gleanmer::gmmap
