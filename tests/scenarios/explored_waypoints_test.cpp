// Waypoints in observed free space (explored_waypoints.h) and the navigation-like workload they
// make with gmmap::trajectoryQueries (decision 0024).

#include "gleanmer/scenarios/explored_waypoints.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

#include "gleanmer/gmmap/host.h"
#include "gleanmer/gmmap/query_workload.h"
#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/scenario.h"
#include "gleanmer/scenarios/source_options.h"

namespace gs = gleanmer::scenarios;
namespace gm = gleanmer::gmmap;

namespace {

gs::WaypointSampling fewFrames(int frames) {
  gs::WaypointSampling o;
  o.frames = frames;
  return o;
}

}  // namespace

TEST(ExploredWaypoints, DeterministicAndSeeded) {
  const auto city = gs::loadScenario("city");
  const auto a = gs::sampleExploredWaypoints(*city, 300, 7, fewFrames(4));
  const auto b = gs::sampleExploredWaypoints(*city, 300, 7, fewFrames(4));
  const auto c = gs::sampleExploredWaypoints(*city, 300, 8, fewFrames(4));
  ASSERT_EQ(a.size(), 300u);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

TEST(ExploredWaypoints, LieInObservedFreeSpace) {
  // City frames have exact depth (TartanAir-like): every point strictly before a measured
  // endpoint is outside every obstacle (up to the 1 mm quantisation near the surface).
  const auto city = gs::loadScenario("city");
  const auto w = gs::sampleExploredWaypoints(*city, 2000, 3, fewFrames(6));
  const gs::Scene& scene = *city->scene();
  std::size_t inside = 0;
  for (const gm::Vec3& p : w)
    inside += scene.occupied(Eigen::Vector3f(p.x, p.y, p.z));
  EXPECT_LE(inside, 2u) << "waypoints inside obstacles";  // only f within 1 mm of the surface
  // A zero fraction puts every waypoint on a camera centre of the source.
  gs::WaypointSampling at_camera = fewFrames(6);
  at_camera.max_fraction = 0.0f;
  for (const gm::Vec3& p : gs::sampleExploredWaypoints(*city, 50, 3, at_camera)) {
    bool camera = false;
    for (int i = 0; i < city->frameCount() && !camera; ++i) {
      const Eigen::Vector3f c = city->pose(i).translation;
      camera = c.x() == p.x && c.y() == p.y && c.z() == p.z;
    }
    EXPECT_TRUE(camera) << p.x << " " << p.y << " " << p.z;
  }
}

TEST(ExploredWaypoints, VolumeUniformAlongTheViewCone) {
  // A camera at the origin facing a wall at x = 4 m: a waypoint at fraction f of its ray has
  // x = 4 f. Volume-uniform (the default): P(f < 1/2) = 1/8; uniform in distance: 1/2.
  const auto sc = gs::Scenario::fromJson(R"({
    "name": "wall", "seed": 1,
    "sensor": {"width": 64, "height": 48, "fx": 50, "fy": 50, "cx": 31.5, "cy": 23.5,
               "depth_scale": 5000, "max_range_m": 10},
    "gmmap": {"preset": "tum"},
    "trajectory": {"fps": 10, "keyframes": [
      {"t": 0, "position": [0, 0, 1], "look_at": [5, 0, 1]},
      {"t": 1, "position": [0, 0, 1], "look_at": [5, 0, 1]}]},
    "scene": {"objects": [{"type": "box", "min": [4, -50, -50], "max": [5, 50, 50]}]}
  })",
                                         "wall.json");
  auto halfShare = [&](bool volume) {
    gs::WaypointSampling o = fewFrames(3);
    o.volume_uniform = volume;
    const auto w = gs::sampleExploredWaypoints(*sc, 4000, 5, o);
    std::size_t half = 0;
    for (const gm::Vec3& p : w) {
      EXPECT_LE(p.x, 4.0001f);
      half += p.x < 2.0f;
    }
    return static_cast<double>(half) / static_cast<double>(w.size());
  };
  EXPECT_NEAR(halfShare(true), 0.125, 0.02);
  EXPECT_NEAR(halfShare(false), 0.5, 0.03);
}

TEST(ExploredWaypoints, NavigationWorkloadIsInExploredSpaceOfTheBuiltMap) {
  // Map of the first 45 room frames; waypoints from the same frames. Under the built map most
  // waypoints and path coordinates are covered by Gaussians (not the unexplored prior), far
  // more than with paths between uniform points of the map's bounding box.
  gs::SourceOptions so;
  so.scenario = "room";
  so.frames = 45;
  const auto src = gs::openSource(so);
  gm::HostByteStorage storage(64u << 20);
  gm::HostMap map(storage, src->intrinsics(), src->params());
  gm::HostMapBuilder builder(map);
  for (int i = 0; i < src->frameCount(); ++i) {
    const gs::Frame f = src->frame(i);
    builder.integrate(f.depth, f.pose);
  }
  auto explored_share = [&](const std::vector<gm::Vec3>& xs) {
    gm::HostRegressor r(map);
    std::size_t covered = 0;
    for (const gm::Vec3& x : xs) {
      const gm::Count before = r.counters().evaluations;
      r.query(x);
      covered += r.counters().evaluations > before;
    }
    return static_cast<double>(covered) / static_cast<double>(xs.size());
  };
  const auto waypoints = gs::sampleExploredWaypoints(*src, 400, 1, fewFrames(8));
  const double at_waypoints = explored_share(waypoints);
  const auto path = gm::trajectoryQueries(waypoints, 5000, {1, 0.1f});
  const double on_paths = explored_share(path);
  gm::Box3 bounds;
  ASSERT_TRUE(map.bounds(bounds));
  const double in_box = explored_share(gm::trajectoryQueries(bounds, 5000, {1, 0.1f}));
  EXPECT_GT(at_waypoints, 0.9);
  EXPECT_GT(on_paths, 0.85);
  EXPECT_GT(on_paths, in_box + 0.2) << "box " << in_box;
  // Roadmap legs (the default, k nearest) stay in explored space more than legs to any candidate,
  // which cut across unobserved pockets.
  const double any_legs =
      explored_share(gm::trajectoryQueries(waypoints, 5000, {1, 0.1f, 0.0f, gm::kAnyWaypoint}));
  EXPECT_GT(on_paths, any_legs) << "any " << any_legs;
  std::printf(
      "explored share: waypoints %.3f, roadmap paths %.3f, any-candidate paths %.3f, box "
      "%.3f\n",
      at_waypoints, on_paths, any_legs, in_box);
}

TEST(ExploredWaypoints, BadOptionsAndEmptyFrames) {
  const auto room = gs::loadScenario("room");
  gs::WaypointSampling bad = fewFrames(0);
  EXPECT_THROW(gs::sampleExploredWaypoints(*room, 10, 1, bad), std::invalid_argument);
  bad = fewFrames(2);
  bad.min_fraction = 0.8f;
  bad.max_fraction = 0.5f;
  EXPECT_THROW(gs::sampleExploredWaypoints(*room, 10, 1, bad), std::invalid_argument);
  EXPECT_TRUE(gs::sampleExploredWaypoints(*room, 0, 1, fewFrames(2)).empty());
  // Every pixel beyond max_depth: nothing observed within range.
  gs::WaypointSampling near = fewFrames(2);
  near.max_depth = 0.01f;
  near.max_pixel_draws = 64;
  try {
    gs::sampleExploredWaypoints(*room, 10, 1, near);
    ADD_FAILURE();
  } catch (const gs::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no valid depth pixel"), std::string::npos) << e.what();
  }
}
