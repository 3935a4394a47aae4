// Stage-level tests against hand-computed small cases: slab table, back-projection, scanline
// segmentation, segment fusion, occupied Gaussian creation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gleanmer/gmmap/frame_processor.h"
#include "gleanmer/gmmap/hellinger.h"
#include "test_util.h"

namespace gleanmer::gmmap {
namespace {

using testing::constantDepth;
using testing::rowPoints;
using testing::smallCamera;

TEST(SlabTable, ReproducesTheSpecTables) {
  CameraIntrinsics tum;  // 640x480, f = 525
  const SlabTable t(tum, presetTumRoom());
  ASSERT_EQ(t.size(), 14);
  EXPECT_NEAR(t.slope(), 0.457f, 5e-4f);
  const float expect_len[] = {0.5f, 0.5f, 0.5f, 0.686f, 0.999f, 1.456f, 2.0f};
  for (int i = 0; i < 7; ++i)
    EXPECT_NEAR(t.length(i), expect_len[i], 1e-3f) << i;
  for (int i = 6; i < 14; ++i)
    EXPECT_EQ(t.length(i), 2.0f) << i;
  EXPECT_NEAR(t.upper(3), 2.186f, 1e-3f);
  EXPECT_NEAR(t.upper(13), 20.641f, 2e-3f);
  // depthIndex: bounds strictly below z.
  EXPECT_EQ(t.depthIndex(0.5f), 0);
  EXPECT_EQ(t.depthIndex(0.5001f), 1);
  EXPECT_EQ(t.depthIndex(2.0f), 3);
  EXPECT_EQ(t.depthIndex(20.0f), 13);

  CameraIntrinsics ta;  // TartanAir: f = 320, c = (320, 240)
  ta.fx = ta.fy = 320.0f;
  ta.cx = 320.0f;
  ta.cy = 240.0f;
  const SlabTable s(ta, presetTartanAirSoulcity());
  ASSERT_EQ(s.size(), 13);
  EXPECT_NEAR(s.slope(), 0.75f, 1e-4f);
  EXPECT_NEAR(s.length(2), 0.75f, 1e-4f);
  EXPECT_NEAR(s.length(3), 1.3125f, 1e-3f);
  const SlabTable g(ta, presetTartanAirGascola());
  ASSERT_EQ(g.size(), 11);
  EXPECT_NEAR(g.length(2), 0.9f, 1e-4f);
  EXPECT_NEAR(g.length(3), 1.575f, 1e-3f);
  EXPECT_EQ(g.length(10), 2.4f);
}

TEST(DepthDecoder, BackProjectsAndSkipsInvalidPixels) {
  const CameraIntrinsics k = smallCamera(8, 4);
  DepthDecoder dec(k, 20.0f);
  RawDepthImage raw;
  raw.width = 8;
  raw.height = 4;
  raw.scale = 5000.0f;
  raw.units.assign(32, 10000);   // 2 m
  raw.units[8 * 2 + 1] = 0;      // no return
  raw.units[8 * 2 + 2] = 65535;  // 13.107 m, valid
  std::vector<RowPoint> pts;
  DecodeCounters c;
  dec.decodeRow(raw, 2, pts, c);
  ASSERT_EQ(pts.size(), 7u);
  EXPECT_EQ(pts[0].u, 0);
  EXPECT_EQ(pts[1].u, 2);
  const float d = 2.0f;
  EXPECT_FLOAT_EQ(pts[0].p.x, (0.0f - k.cx) * d / k.fx);
  EXPECT_FLOAT_EQ(pts[0].p.y, (2.0f - k.cy) * d / k.fy);
  EXPECT_FLOAT_EQ(pts[0].p.z, 2.0f);
  EXPECT_FLOAT_EQ(pts[1].p.z, 65535.0f / 5000.0f);
  EXPECT_EQ(c.invalid_zero, 1u);
  EXPECT_EQ(c.valid_pixels, 7u);

  DepthImage m = constantDepth(k, 25.0f);  // beyond max_depth
  m.metres[3] = std::nanf("");
  m.metres[5] = 3.0f;
  DecodeCounters c2;
  dec.decodeRow(m, 0, pts, c2);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(pts[0].u, 5);
  EXPECT_EQ(c2.invalid_nan, 1u);
  EXPECT_EQ(c2.invalid_far, 6u);
}

// The row loop runs 4 pixels at a time with a scalar tail: every kind of pixel in every lane
// position and in the tail gives the points and counters of the per-pixel rule, whatever the
// output vector held before.
TEST(DepthDecoder, VectorBlocksAndTailMatchThePerPixelRule) {
  const CameraIntrinsics k = smallCamera(11, 4);
  DepthDecoder dec(k, 20.0f);
  const float nan = std::nanf("");
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<std::vector<float>> rows = {
      {1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f, 8.0f, 9.0f, 10.0f, 11.0f},
      {0.0f, -0.0f, -1.0f, nan, 25.0f, inf, 20.0f, 0.5f, nan, 3.0f, 0.0f},
      {2.0f, nan, 2.0f, 21.0f, 2.0f, 2.0f, 0.0f, 2.0f, 2.0f, 2.0f, 30.0f},
      {nan, nan, nan, nan, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f}};
  std::vector<RowPoint> pts(40);  // stale content and size from an earlier row
  for (int v = 0; v < 4; ++v) {
    const std::vector<float>& d = rows[static_cast<std::size_t>(v)];
    DecodeCounters c;
    dec.backProjectRow(d.data(), 11, v, pts, c);
    std::size_t n = 0;
    Count zero = 0, nans = 0, far = 0;
    const float ray_y = (static_cast<float>(v) - k.cy) / k.fy;
    for (int u = 0; u < 11; ++u) {
      const float z = d[static_cast<std::size_t>(u)];
      if (std::isnan(z)) {
        ++nans;
      } else if (!(z > 0.0f)) {
        ++zero;
      } else if (z > 20.0f) {
        ++far;
      } else {
        ASSERT_LT(n, pts.size()) << "row " << v;
        EXPECT_EQ(pts[n].u, u) << "row " << v;
        EXPECT_EQ(pts[n].p.x, ((static_cast<float>(u) - k.cx) / k.fx) * z) << "row " << v;
        EXPECT_EQ(pts[n].p.y, ray_y * z) << "row " << v;
        EXPECT_EQ(pts[n].p.z, z) << "row " << v;
        ++n;
      }
    }
    EXPECT_EQ(pts.size(), n) << "row " << v;
    EXPECT_EQ(c.valid_pixels, n);
    EXPECT_EQ(c.invalid_zero, zero) << "row " << v;
    EXPECT_EQ(c.invalid_nan, nans) << "row " << v;
    EXPECT_EQ(c.invalid_far, far) << "row " << v;
    EXPECT_EQ(c.pixels, 11u);
  }
}

TEST(ScanlineSegmentation, FlatRowIsOneSegment) {
  const CameraIntrinsics k = smallCamera(64, 48);
  const GmmapParams p = presetTumRoom();
  const SlabTable slabs(k, p);
  ScanlineSegmenter ss(k, p, slabs);
  std::vector<Segment> out;
  SegmentationCounters c;
  ss.processRow(rowPoints(k, 10, std::vector<float>(64, 2.0f)), out, c);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].n, 64u);
  EXPECT_EQ(out[0].left_pixel, 0);
  EXPECT_EQ(out[0].right_pixel, 63);
  EXPECT_EQ(out[0].depth_idx, slabs.depthIndex(2.0f));
  EXPECT_EQ(c.segments_created, 1u);
  EXPECT_EQ(c.stage1_tests, 16u);  // N = 1..16 use stage 1
  EXPECT_EQ(c.stage2_tests, 63u - 16u);
}

TEST(ScanlineSegmentation, DepthDiscontinuitySplitsSegments) {
  const CameraIntrinsics k = smallCamera(64, 48);
  const GmmapParams p = presetTumRoom();
  const SlabTable slabs(k, p);
  ScanlineSegmenter ss(k, p, slabs);
  std::vector<float> d(64, 2.0f);
  for (int u = 32; u < 64; ++u)
    d[static_cast<std::size_t>(u)] = 3.0f;  // 1 m step > noise_thresh
  std::vector<Segment> out;
  SegmentationCounters c;
  ss.processRow(rowPoints(k, 10, d), out, c);
  ASSERT_EQ(out.size(), 2u);
  // End of row: newest first.
  EXPECT_EQ(out[0].left_pixel, 32);
  EXPECT_EQ(out[0].n, 32u);
  EXPECT_EQ(out[1].left_pixel, 0);
  EXPECT_EQ(out[1].right_pixel, 31);
}

TEST(ScanlineSegmentation, GapBeyondOccXtAndSparseSegments) {
  const CameraIntrinsics k = smallCamera(64, 48);
  const GmmapParams p = presetTumRoom();
  const SlabTable slabs(k, p);
  ScanlineSegmenter ss(k, p, slabs);
  std::vector<float> d(64, 0.0f);
  for (int u = 0; u < 20; ++u)
    d[static_cast<std::size_t>(u)] = 2.0f;
  // A gap of exactly occ_x_t columns (u = 19 -> 29) still joins; the next piece is too short.
  for (int u = 29; u < 40; ++u)
    d[static_cast<std::size_t>(u)] = 2.0f;
  // A gap of 11 columns (39 -> 50) starts a new segment of 5 points: discarded (N <= sparse_t).
  for (int u = 50; u < 55; ++u)
    d[static_cast<std::size_t>(u)] = 2.0f;
  std::vector<Segment> out;
  SegmentationCounters c;
  ss.processRow(rowPoints(k, 10, d), out, c);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].n, 31u);
  EXPECT_EQ(out[0].right_pixel, 39);
  EXPECT_EQ(c.segments_discarded, 1u);
}

TEST(ScanlineSegmentation, QueueEvictsTheOldestAndKeepsBetaSegments) {
  const CameraIntrinsics k = smallCamera(64, 48);
  const GmmapParams p = presetTumRoom();  // beta = 2
  const SlabTable slabs(k, p);
  ScanlineSegmenter ss(k, p, slabs);
  // Three interleaved depth layers: a (2 m), b (3 m), c (4 m) repeating by blocks of 8.
  std::vector<float> d(64);
  for (int u = 0; u < 64; ++u)
    d[static_cast<std::size_t>(u)] = 2.0f + static_cast<float>((u / 8) % 3);
  std::vector<Segment> out;
  SegmentationCounters c;
  ss.processRow(rowPoints(k, 10, d), out, c);
  // Block 0 (2 m) is evicted when block 2 (4 m) starts; later blocks of 2 m start new segments.
  EXPECT_GT(c.segments_evicted, 0u);
  EXPECT_EQ(c.segments_created, c.segments_emitted + c.segments_discarded);
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out[0].left_pixel, 0);  // the first eviction is emitted first
  EXPECT_EQ(out[0].n, 8u);
}

TEST(ScanlineSegmentation, SlopeApproximationMatchesOnAStraightLine) {
  const CameraIntrinsics k = smallCamera(64, 48);
  GmmapParams p = presetTumRoom();
  const SlabTable slabs(k, p);
  // A plane tilted in depth, z = 2 + 0.3 x: along a row, z = 2 / (1 - 0.3 (u - cx) / f).
  std::vector<float> d(64);
  for (int u = 0; u < 64; ++u) {
    d[static_cast<std::size_t>(u)] = 2.0f / (1.0f - 0.3f * (static_cast<float>(u) - k.cx) / k.fx);
  }
  std::vector<Segment> exact, approx;
  SegmentationCounters c1, c2;
  ScanlineSegmenter ss1(k, p, slabs);
  ss1.processRow(rowPoints(k, 10, d), exact, c1);
  p.slope = SlopeMode::kApproximate;
  ScanlineSegmenter ss2(k, p, slabs);
  ss2.processRow(rowPoints(k, 10, d), approx, c2);
  ASSERT_EQ(exact.size(), 1u);
  ASSERT_EQ(approx.size(), 1u);
  EXPECT_EQ(exact[0].n, 64u);
  EXPECT_EQ(approx[0].n, 64u);
  EXPECT_EQ(c1.stage2_tests, c2.stage2_tests);
}

TEST(SlopeHistory, ReturnsTheStateFourColumnsEarlier) {
  SlopeHistory h;
  for (int u = 0; u < 10; ++u)
    h.push(u, static_cast<float>(u), 4);
  EXPECT_EQ(h.asOf(9 - 4).column, 6);  // newest entry with column <= 5 is not kept: oldest kept
  EXPECT_EQ(h.asOf(7).column, 7);
  EXPECT_EQ(h.asOf(100).column, 9);
  SlopeHistory g;
  for (int u = 0; u < 20; u += 2)
    g.push(u, static_cast<float>(u), 4);  // 12..18 kept
  EXPECT_EQ(g.asOf(15).column, 14);
  EXPECT_EQ(g.asOf(16).column, 16);
  EXPECT_EQ(g.asOf(16).slope, 16.0f);
}

TEST(SegmentFusion, FlatWallGivesOnePlanarGaussianWithTheExpectedMoments) {
  const CameraIntrinsics k = smallCamera(64, 48);
  const GmmapParams p = presetTumRoom();
  FrameProcessor fp(k, p);
  FrameGaussians out;
  FrameCounters c;
  fp.process(constantDepth(k, 2.0f), out, c);
  ASSERT_EQ(out.occupied.size(), 1u);
  const Gaussian& g = out.occupied[0];
  EXPECT_EQ(g.n, 64u * 48u);
  // Expected moments in double from the pixel grid.
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, w = 0;
  const double n = 64.0 * 48.0;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const double x = (u - static_cast<double>(k.cx)) * 2.0 / 525.0;
      const double y = (v - static_cast<double>(k.cy)) * 2.0 / 525.0;
      sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
      w += std::sqrt(x * x + y * y + 4.0);
    }
  }
  const double vx = (sxx - sx * sx / n) / (n - 1), vy = (syy - sy * sy / n) / (n - 1);
  EXPECT_NEAR(g.mean.x, sx / n, 1e-5);
  EXPECT_NEAR(g.mean.y, sy / n, 1e-5);
  EXPECT_NEAR(g.mean.z, 2.0, 1e-6);
  EXPECT_NEAR(g.w, w, w * 1e-5);
  const Sym3 cov = g.chol.covariance();
  // The reference regularisation adds 1e-5 I (all three axes) when the depth variance is ~0.
  ASSERT_EQ(c.gaussians.cholesky_regularized, 1u);
  ASSERT_EQ(c.gaussians.regularization_steps, 1u);
  EXPECT_NEAR(cov.xx, vx + 1e-5, vx * 1e-4);
  EXPECT_NEAR(cov.yy, vy + 1e-5, vy * 1e-4);
  EXPECT_NEAR(cov.yx, 0.0, 1e-6);
  // Planar: depth variance is only the regularisation (1e-5 m^2 or less), normal along z.
  EXPECT_LT(cov.zz, 2e-5f);
  HellingerCounters hc;
  const Vec3 normal = smallestEigenvector(cov, hc);
  EXPECT_GT(std::abs(normal.z), 0.999f);
  EXPECT_EQ(c.sf.clusters_kept, 1u);
  // Free space: the slabs in front of the wall.
  EXPECT_FALSE(out.free.empty());
  for (const Gaussian& f : out.free) {
    EXPECT_TRUE(f.is_free);
    EXPECT_LT(f.mean.z, 2.0f);
  }
}

TEST(SegmentFusion, OnlyClustersFromEarlierRowsAreCandidates) {
  const CameraIntrinsics k = smallCamera(64, 48);
  const GmmapParams p = presetTumRoom();
  const SlabTable slabs(k, p);
  SegmentFusion sf(k, p, slabs);
  ScanlineSegmenter ss(k, p, slabs);
  SegmentationCounters sc;
  SegmentFusionCounters fc;
  std::vector<Segment> segs, done;
  sf.beginFrame();
  ss.processRow(rowPoints(k, 0, std::vector<float>(64, 2.0f)), segs, sc);
  sf.processRow(segs, false, done, fc);
  ASSERT_EQ(sf.incomplete().size(), 1u);
  // Row 1: two segments at different depths; the one at 2 m merges, the one at 3 m starts a
  // cluster that is not a candidate for later segments of the same row.
  std::vector<float> d(64, 2.0f);
  for (int u = 40; u < 64; ++u)
    d[static_cast<std::size_t>(u)] = 3.0f;
  ss.processRow(rowPoints(k, 1, d), segs, sc);
  ASSERT_EQ(segs.size(), 2u);
  sf.processRow(segs, false, done, fc);
  EXPECT_EQ(fc.merges, 1u);
  EXPECT_EQ(sf.incomplete().size(), 2u);
  EXPECT_EQ(sf.incomplete()[0].num_lines, 2);
  EXPECT_EQ(sf.incomplete()[1].num_lines, 1);
  EXPECT_TRUE(done.empty());
}

TEST(SegmentFusion, PruningKeepsClustersWithEnoughPixelsOrLines) {
  const CameraIntrinsics k = smallCamera(300, 48);
  const GmmapParams p = presetTumRoom();  // num_pixels_t 200, num_line_t 16
  const SlabTable slabs(k, p);
  // One long row (N = 250 >= 200, 1 line; at 1.01 m it fits slab 2's 0.5 m width limit) is kept;
  // a short 3-row strip (N = 3 * 40 = 120 < 200, 3 lines < 16) is pruned.
  {
    FrameProcessor fp(k, p);
    DepthImage img = constantDepth(k, 0.0f);
    for (int u = 0; u < 250; ++u)
      img.metres[static_cast<std::size_t>(5) * 300 + u] = 1.01f;
    FrameGaussians out;
    FrameCounters c;
    fp.process(img, out, c);
    EXPECT_EQ(c.sf.clusters_kept, 1u);
    ASSERT_EQ(out.occupied.size(), 1u);
    EXPECT_EQ(out.occupied[0].n, 250u);
  }
  {
    FrameProcessor fp(k, p);
    DepthImage img = constantDepth(k, 0.0f);
    for (int v = 5; v < 8; ++v) {
      for (int u = 0; u < 40; ++u)
        img.metres[static_cast<std::size_t>(v) * 300 + u] = 1.2f;
    }
    FrameGaussians out;
    FrameCounters c;
    fp.process(img, out, c);
    EXPECT_EQ(c.sf.clusters_kept, 0u);
    EXPECT_EQ(c.sf.clusters_pruned, 1u);
    EXPECT_TRUE(out.occupied.empty());
  }
}

TEST(GaussianCreation, OccupiedFromSumsMatchesTheUnbiasedEstimate) {
  // Points (0,0,1), (2,0,1), (0,2,1), (2,2,3): mean (1,1,1.5).
  const Vec3 pts[4] = {{0, 0, 1}, {2, 0, 1}, {0, 2, 1}, {2, 2, 3}};
  Vec3 s;
  Sym3 j;
  for (const Vec3& q : pts) {
    s += q;
    j += outer(q);
  }
  Gaussian g;
  GaussianCounters c;
  ASSERT_TRUE(makeOccupiedGaussian(4, 10.0f, s, j, g, c));
  EXPECT_EQ(g.mean, (Vec3{1.0f, 1.0f, 1.5f}));
  const Sym3 cov = g.chol.covariance();
  // Sum of squared deviations / (N - 1): xx = 4/3, yy = 4/3, zz = 3/3, xy = 0, xz = 2/3, yz = 2/3.
  EXPECT_NEAR(cov.xx, 4.0 / 3.0, 1e-6);
  EXPECT_NEAR(cov.yy, 4.0 / 3.0, 1e-6);
  EXPECT_NEAR(cov.zz, 1.0, 1e-6);
  EXPECT_NEAR(cov.yx, 0.0, 1e-6);
  EXPECT_NEAR(cov.zx, 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(cov.zy, 2.0 / 3.0, 1e-6);
  EXPECT_EQ(c.cholesky_regularized, 0u);
}

TEST(GaussianCreation, DegenerateCovarianceIsRegularisedLikeTheReference) {
  // Collinear points: rank-1 covariance needs the 1e-5 I loop.
  Vec3 s;
  Sym3 j;
  for (int i = 0; i < 10; ++i) {
    const Vec3 q{static_cast<float>(i), 0.0f, 2.0f};
    s += q;
    j += outer(q);
  }
  Gaussian g;
  GaussianCounters c;
  ASSERT_TRUE(makeOccupiedGaussian(10, 1.0f, s, j, g, c));
  EXPECT_EQ(c.cholesky_regularized, 1u);
  EXPECT_GE(c.regularization_steps, 1u);
  const Sym3 cov = g.chol.covariance();
  EXPECT_GT(cov.yy, 0.0f);
  EXPECT_LE(cov.yy, 1.2e-4f);
  // A NaN sum cannot be regularised: the Gaussian is dropped, not looped on forever.
  Sym3 bad = j;
  bad.xx = std::nanf("");
  EXPECT_FALSE(makeOccupiedGaussian(10, 1.0f, s, bad, g, c));
  EXPECT_EQ(c.dropped_degenerate, 1u);
}

}  // namespace
}  // namespace gleanmer::gmmap
