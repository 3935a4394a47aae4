#pragma once
// Stage 2: scanline segmentation (SS), one image row at a time (docs/gmmap.md section 1).

#include <cstdint>
#include <vector>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/depth_decoder.h"
#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/segment.h"
#include "gleanmer/gmmap/slab_table.h"

namespace gleanmer::gmmap {

class ScanlineSegmenter {
 public:
  ScanlineSegmenter(const CameraIntrinsics& k, const GmmapParams& p, const SlabTable& slabs);

  // Segments one row: the row's valid points in column order -> the emitted segments (N >
  // sparse_t) in emission order (evictions first, then the queue newest first). `out` is
  // cleared first.
  void processRow(const std::vector<RowPoint>& points, std::vector<Segment>& out,
                  SegmentationCounters& c);

 private:
  // A maximal run of consecutive row points [begin, end) accepted by one segment instance.
  struct PointRun {
    int instance;
    int begin;
    int end;
  };

  // What the SS tests read of a point besides its coordinates (functions of its depth only).
  struct PointTests {
    float t_x, t_z, max_len2;  // adaptive thresholds; squared slab length of its slab
    int depth_idx;             // its slab
  };

  // What the SS tests read and write per pixel: a SegmentCore without its sums, points as
  // (x, y, z, l) lanes (each lane the same IEEE operation as the Vec3 arithmetic; the tests and
  // the geometry read lanes 0-2 only, l = |p| is there for the sums pass).
  struct SlotState {
    Lanes4 left_point{};   // first point
    Lanes4 right_point{};  // last point
    Lanes4 line_vec{};     // sum over points i >= 2 of (p_i - p_L)
    std::uint32_t n = 0;
    int left_pixel = 0;
    int right_pixel = 0;
    float slope = 0.0f;
    float plane_width = 0.0f;
    int depth_idx = 0;
  };

  // Per row, before the decisions: the points as lanes, their thresholds and slabs, and the
  // per-point coefficients of the sums (element-wise, four points per vector operation).
  template <bool kPixelRays>
  [[gnu::always_inline]] inline void preparePoints(const std::vector<RowPoint>& points);
  // The decision pass of one row: every SS test, every counter and the scanline geometry of
  // the segments, no sums. Records which segment instance took each point (as runs) and which
  // output segment each instance became (-1: discarded).
  template <bool kApproximate>
  [[gnu::always_inline]] inline void segmentRow(const std::vector<RowPoint>& points,
                                                std::vector<Segment>& out, SegmentationCounters& c);
  // segmentRow's fast path once the newest segment is past stage 1.
  template <bool kApproximate>
  [[gnu::always_inline]] static inline bool extendStage2(
      SlotState& hot, SlopeHistory* hist, const Lanes4* lanes, const PointTests* tests,
      const RowPoint* pts, std::size_t np, int occ_x_t, int lag, std::size_t& i, Count& n_stage2);
  // The sums pass: the sums of every emitted segment, its points in the order they were added.
  template <bool kPixelRays>
  [[gnu::always_inline]] inline void accumulateSums(std::vector<Segment>& out) const;

  // Adds a point to a segment's scanline geometry (the SS datapath's update; no sums).
  static void addPoint(const Lanes4& p, int u, int depth_idx, SlotState& seg);
  void emit(int slot, std::vector<Segment>& out, Count& emitted, Count& discarded);

  GmmapParams p_;
  const SlabTable* slabs_;
  float s_over_f_;  // adaptive_thresh_scale / min(fx, fy)
  bool pixel_rays_;
  bool approximate_slope_;

  // The queue of incomplete segments: order_[0..count) are slots, order_[0] the newest.
  std::vector<SlotState> slots_;    // beta + 1
  std::vector<SlopeHistory> hist_;  // beta + 1 (SlopeMode::kApproximate)
  std::vector<int> order_;          // beta + 1
  std::vector<int> free_slots_;     // beta + 1
  std::vector<int> slot_instance_;  // beta + 1: the segment instance in each slot
  // Per row (buffers reused across rows and frames): the points as lanes and their tests, the
  // point runs, and the output segment of each segment instance (instances are numbered per
  // row in creation order).
  std::vector<Lanes4> lanes_;
  std::vector<PointTests> tests_;
  std::vector<PointRun> runs_;
  std::vector<int> instance_out_;
  // Per-point coefficients of the sums (pixel-rays basis only): r = 1/z, a = l/2, b = l * (1/3),
  // a r^2, b r^3, in blocks of 4 points (4 r, then 4 a, ...). l = |p| is lane 3 of lanes_.
  static constexpr std::size_t kCoefsPerPoint = 5;
  std::vector<float> coef_;
};

}  // namespace gleanmer::gmmap
