// The OctoMap baseline on a flat wall: which pixels it inserts (GMMap's validity rule), where the
// pose puts them, how unknown space scores, and its limits.
#include "gleanmer/baselines/octomap_baseline.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace {

namespace gb = gleanmer::baselines;
namespace gm = gleanmer::gmmap;

gm::CameraIntrinsics smallCamera() {
  gm::CameraIntrinsics k;
  k.width = 32;
  k.height = 24;
  k.fx = k.fy = 30.0f;
  k.cx = 15.5f;
  k.cy = 11.5f;
  return k;
}

// Every pixel at depth z (metres), in units of 1/5000 m.
gm::RawDepthImage wall(const gm::CameraIntrinsics& k, float z) {
  gm::RawDepthImage d;
  d.width = k.width;
  d.height = k.height;
  d.scale = 5000.0f;
  d.units.assign(static_cast<std::size_t>(k.width * k.height),
                 static_cast<std::uint16_t>(z * d.scale));
  return d;
}

TEST(OctomapBaseline, WallIsOccupiedTheRayFreeAndBehindItUnknown) {
  const gm::CameraIntrinsics k = smallCamera();
  gb::OctomapBaseline m(0.05, k, 5.0f);
  gm::RawDepthImage d = wall(k, 2.0f);
  d.units[0] = 0;  // invalid pixels are not inserted
  EXPECT_EQ(m.integrate(d, gm::Pose{}), static_cast<std::size_t>(k.width * k.height - 1));
  EXPECT_GT(m.occupancy({0.0f, 0.0f, 2.0f}), 0.5f);
  EXPECT_LT(m.occupancy({0.0f, 0.0f, 1.0f}), 0.5f);
  EXPECT_EQ(m.occupancy({0.0f, 0.0f, 3.0f}), 0.5f);  // unknown, as GMMap's unexplored prior
  EXPECT_NEAR(m.sensorModel().prob_hit, 0.7, 1e-6);
  EXPECT_NEAR(m.sensorModel().prob_miss, 0.4, 1e-6);
  const std::vector<gm::Vec3> xs = {{0.0f, 0.0f, 2.0f}, {0.0f, 0.0f, 3.0f}, {5.0f, 5.0f, 5.0f}};
  std::vector<float> occ(xs.size());
  EXPECT_EQ(m.queryAll(xs, occ), 2u);
  EXPECT_EQ(occ[0], m.occupancy(xs[0]));
  EXPECT_EQ(occ[2], 0.5f);
}

TEST(OctomapBaseline, PixelsBeyondMaxDepthAreDroppedAsGmmapDropsThem) {
  const gm::CameraIntrinsics k = smallCamera();
  gb::OctomapBaseline m(0.05, k, 1.5f);
  EXPECT_EQ(m.integrate(wall(k, 2.0f), gm::Pose{}), 0u);
  EXPECT_EQ(m.occupancy({0.0f, 0.0f, 1.0f}), 0.5f);  // no ray cleared either
  EXPECT_EQ(m.nodes(), 0u);
}

TEST(OctomapBaseline, PoseMovesThePointsCameraToWorld) {
  const gm::CameraIntrinsics k = smallCamera();
  gb::OctomapBaseline m(0.05, k, 5.0f);
  gm::Pose p;
  p.translation = {10.0f, 0.0f, 0.0f};
  m.integrate(wall(k, 2.0f), p);
  EXPECT_GT(m.occupancy({10.0f, 0.0f, 2.0f}), 0.5f);
  EXPECT_EQ(m.occupancy({0.0f, 0.0f, 2.0f}), 0.5f);
}

TEST(OctomapBaseline, CoarserVoxelsTakeLessMemory) {
  const gm::CameraIntrinsics k = smallCamera();
  gb::OctomapBaseline fine(0.05, k, 5.0f), coarse(0.2, k, 5.0f);
  fine.integrate(wall(k, 2.0f), gm::Pose{});
  coarse.integrate(wall(k, 2.0f), gm::Pose{});
  EXPECT_GT(fine.memoryUsageBytes(), coarse.memoryUsageBytes());
  EXPECT_GT(fine.binaryFileBytes(), coarse.binaryFileBytes());
  EXPECT_GT(coarse.binaryFileBytes(), 100u);  // header + data
  EXPECT_GT(fine.fullFileBytes(), coarse.fullFileBytes());
  EXPECT_GT(fine.fullFileBytes(), fine.binaryFileBytes());  // a float per node, not 2 bits
  EXPECT_GT(fine.nodes(), fine.leafNodes());
  // Writing the .bt leaves the tree's probabilities as they were.
  const float before = fine.occupancy({0.0f, 0.0f, 1.0f});
  fine.binaryFileBytes();
  EXPECT_EQ(fine.occupancy({0.0f, 0.0f, 1.0f}), before);
}

TEST(OctomapBaseline, RefusesResolutionsOutsideItsRangeAndStopsAtItsNodeBudget) {
  const gm::CameraIntrinsics k = smallCamera();
  EXPECT_THROW(gb::OctomapBaseline(0.005, k, 5.0f), std::invalid_argument);
  EXPECT_THROW(gb::OctomapBaseline(20.0, k, 5.0f), std::invalid_argument);
  EXPECT_THROW(gb::OctomapBaseline(0.05, k, 5.0f, 0), std::invalid_argument);
  gb::OctomapBaseline m(0.05, k, 5.0f, 50);
  EXPECT_THROW(m.integrate(wall(k, 2.0f), gm::Pose{}), gb::NodeBudgetError);
  gm::RawDepthImage bad = wall(k, 2.0f);
  bad.units.pop_back();
  gb::OctomapBaseline n(0.05, k, 5.0f);
  EXPECT_THROW(n.integrate(bad, gm::Pose{}), std::invalid_argument);
}

}  // namespace
