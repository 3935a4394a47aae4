// Scanline segmentation pinned to the output of its single-pass implementation (before the speed
// work of decision 0015): the segments of 640 x 480 synthetic-room frames, every field and every
// lane of their sums, and the SS counters, hashed. The expected hashes were produced by the
// single-pass code (commit 0b7b670) compiled with the library's float flags; a change of any bit
// of any segment or counter fails the test.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "gleanmer/gmmap/depth_decoder.h"
#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/scanline_segmenter.h"
#include "gleanmer/gmmap/slab_table.h"
#include "synthetic_room.h"

namespace gleanmer::gmmap {
namespace {

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  template <class T>
  void add(const T& v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    for (const unsigned char c : b) {
      h ^= c;
      h *= 1099511628211ull;
    }
  }
  void add(const Vec3& v) {
    add(v.x);
    add(v.y);
    add(v.z);
  }
};

void addSegment(Fnv1a& f, const Segment& s) {
  f.add(s.n);
  const Lanes4* sums[] = {&s.sums.raw0, &s.sums.raw1, &s.sums.raw2, &s.sums.re0, &s.sums.re1,
                          &s.sums.re2,  &s.sums.b0,   &s.sums.b1,   &s.sums.b2};
  for (const Lanes4* l : sums) {
    for (int k = 0; k < 4; ++k)
      f.add((*l)[k]);
  }
  f.add(s.left_point);
  f.add(s.right_point);
  f.add(s.left_pixel);
  f.add(s.right_pixel);
  f.add(s.line_vec);
  f.add(s.slope);
  f.add(s.plane_width);
  f.add(s.depth_idx);
  f.add(s.plane_vec);
  f.add(s.up_mean);
  f.add(s.plane_len);
  f.add(s.num_lines);
  f.add(s.updated);
}

const std::vector<RawDepthImage>& frames() {
  static const std::vector<RawDepthImage> f = [] {
    std::vector<RawDepthImage> out;
    const testing::SyntheticRoom room;
    const CameraIntrinsics k;  // 640 x 480, f = 525
    for (int i = 0; i < 3; ++i) {
      out.push_back(room.render(k, testing::SyntheticRoom::trajectory(7 * i), 5000.0f, 0.003f,
                                static_cast<std::uint32_t>(i + 1)));
    }
    return out;
  }();
  return f;
}

std::uint64_t segmentationHash(FreeBasesMethod free_bases, SlopeMode slope) {
  const CameraIntrinsics k;
  GmmapParams p = presetTumRoom();
  p.free_bases = free_bases;
  p.slope = slope;
  const SlabTable slabs(k, p);
  const DepthDecoder dec(k, p.max_depth);
  ScanlineSegmenter ss(k, p, slabs);
  std::vector<RowPoint> points;
  std::vector<Segment> segments;
  DecodeCounters dc;
  SegmentationCounters sc;
  Fnv1a f;
  for (const RawDepthImage& img : frames()) {
    for (int v = 0; v < img.height; ++v) {
      dec.decodeRow(img, v, points, dc);
      ss.processRow(points, segments, sc);
      f.add(segments.size());
      for (const Segment& s : segments)
        addSegment(f, s);
    }
  }
  for (const Count n : {sc.rows, sc.points, sc.candidate_checks, sc.stage1_tests, sc.stage2_tests,
                        sc.accepts, sc.segments_created, sc.segments_evicted, sc.segments_emitted,
                        sc.segments_discarded, sc.basis_updates}) {
    f.add(n);
  }
  return f.h;
}

TEST(ScanlineSegmenterGolden, SegmentsAndCountersEqualTheSinglePassImplementation) {
  EXPECT_EQ(segmentationHash(FreeBasesMethod::kPixelRays, SlopeMode::kExact),
            16780326527355855176ull);
  EXPECT_EQ(segmentationHash(FreeBasesMethod::kPixelRays, SlopeMode::kApproximate),
            15255779548765550953ull);
  EXPECT_EQ(segmentationHash(FreeBasesMethod::kOccupiedGaussians, SlopeMode::kExact),
            4352371600020581520ull);
  EXPECT_EQ(segmentationHash(FreeBasesMethod::kOccupiedGaussians, SlopeMode::kApproximate),
            13421420537352936808ull);
}

}  // namespace
}  // namespace gleanmer::gmmap
