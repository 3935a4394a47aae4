// The query workloads (query_workload.h): box mode unchanged, and the waypoint mode used for the
// navigation-like workload (decision 0024).

#include "gleanmer/gmmap/query_workload.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "gleanmer/gmmap/errors.h"

using namespace gleanmer::gmmap;

namespace {

// Distance from x to the segment a-b.
float segmentDistance(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const float len2 = dot(ab, ab);
  float t = len2 > 0.0f ? dot(x - a, ab) / len2 : 0.0f;
  t = std::fmin(1.0f, std::fmax(0.0f, t));
  return norm(a + t * ab - x);
}

std::vector<Vec3> someWaypoints() {
  // A 4 x 3 grid of points 2 m apart at two heights, plus one far outlier.
  std::vector<Vec3> w;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j)
      w.push_back({2.0f * static_cast<float>(i), 2.0f * static_cast<float>(j),
                   (i + j) % 2 == 0 ? 1.0f : 1.5f});
  w.push_back({40.0f, 0.0f, 1.0f});
  return w;
}

}  // namespace

TEST(QueryWorkload, BoxModeIgnoresTheWaypointOptions) {
  const Box3 region{{-1, -2, 0}, {5, 4, 3}};
  const auto a = trajectoryQueries(region, 3000, {77, 0.1f});
  const auto b = trajectoryQueries(region, 3000, {77, 0.1f, 2.5f});
  EXPECT_TRUE(a == b);
}

TEST(QueryWorkload, WaypointPathsAreDeterministicAndSeeded) {
  const std::vector<Vec3> w = someWaypoints();
  const auto a = trajectoryQueries(w, 4000, {5, 0.1f});
  const auto b = trajectoryQueries(w, 4000, {5, 0.1f});
  const auto c = trajectoryQueries(w, 4000, {6, 0.1f});
  ASSERT_EQ(a.size(), 4000u);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

TEST(QueryWorkload, WaypointPathsStepAlongSegmentsBetweenCandidates) {
  const std::vector<Vec3> w = someWaypoints();
  const float step = 0.1f;
  const auto q = trajectoryQueries(w, 6000, {11, step});
  ASSERT_EQ(q.size(), 6000u);
  // Every coordinate is within the step of the previous one (the last point of a segment is
  // less than a step before the next waypoint, where the next segment starts).
  for (std::size_t i = 1; i < q.size(); ++i)
    ASSERT_LE(norm(q[i] - q[i - 1]), step * 1.0001f) << i;
  // Runs of equally spaced, collinear points: the segments. Each segment's first point is a
  // waypoint candidate and every point lies on the segment from it to another candidate.
  std::size_t starts = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    bool is_waypoint = false;
    for (const Vec3& c : w)
      is_waypoint = is_waypoint || norm(q[i] - c) == 0.0f;
    if (is_waypoint) ++starts;
    float best = 1e9f;
    for (const Vec3& a : w)
      for (const Vec3& b : w)
        best = std::fmin(best, segmentDistance(q[i], a, b));
    ASSERT_LT(best, 1e-4f) << "coordinate " << i << " is on no segment between candidates";
  }
  EXPECT_GT(starts, 50u);  // many legs in 6000 coordinates (legs are 2-40 m)
  // Inside a leg the spacing is exactly the step (to float rounding).
  std::size_t exact = 0;
  for (std::size_t i = 1; i < q.size(); ++i)
    exact += std::fabs(norm(q[i] - q[i - 1]) - step) < 1e-4f;
  EXPECT_GT(exact, q.size() * 9 / 10);
}

TEST(QueryWorkload, MaxLegPrefersNearbyWaypoints) {
  const std::vector<Vec3> w = someWaypoints();
  // With legs of at most 2.9 m the far outlier (38 m from the grid) is never visited, unless
  // the walk starts there; then its first leg is the fallback to any candidate.
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto q = trajectoryQueries(w, 3000, {seed, 0.1f, 2.9f});
    std::size_t far = 0;
    for (std::size_t i = 1; i < q.size(); ++i)
      far += q[i].x > 7.0f;
    EXPECT_LT(far, 400u) << "seed " << seed;  // at most the one fallback leg back (38 m)
    for (std::size_t i = 1; i < q.size(); ++i)
      ASSERT_LE(norm(q[i] - q[i - 1]), 0.1001f);
  }
  // Without the limit and with any candidate as the next one, the outlier is visited again and
  // again.
  const auto any = trajectoryQueries(w, 20000, {1, 0.1f, 0.0f, kAnyWaypoint});
  std::size_t far = 0;
  for (const Vec3& x : any)
    far += x.x > 7.0f;
  EXPECT_GT(far, 2000u);
}

TEST(QueryWorkload, DegenerateWaypointListsStillYieldCoordinates) {
  const auto one = trajectoryQueries(std::vector<Vec3>{{1, 2, 3}}, 10, {});
  ASSERT_EQ(one.size(), 10u);
  for (const Vec3& x : one)
    EXPECT_TRUE(x == (Vec3{1, 2, 3}));
  const auto same = trajectoryQueries(std::vector<Vec3>{{1, 2, 3}, {1, 2, 3}}, 5, {});
  EXPECT_EQ(same.size(), 5u);
  const auto close = trajectoryQueries(std::vector<Vec3>{{0, 0, 0}, {0.05f, 0, 0}}, 7, {});
  EXPECT_EQ(close.size(), 7u);
}

TEST(QueryWorkload, BadWaypointInput) {
  EXPECT_THROW(trajectoryQueries(std::vector<Vec3>{}, 10), InputError);
  EXPECT_THROW(trajectoryQueries(std::vector<Vec3>{{0, 0, 0}, {NAN, 0, 0}}, 10), InputError);
  EXPECT_THROW(trajectoryQueries(std::vector<Vec3>{{0, 0, 0}}, 10, {1, 0.0f}), InputError);
  EXPECT_THROW(trajectoryQueries(std::vector<Vec3>{{0, 0, 0}}, 10, {1, 0.1f, -1.0f}), InputError);
  try {
    trajectoryQueries(std::vector<Vec3>{{0, 0, 0}, {1, 1, INFINITY}}, 10);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 1"), std::string::npos) << e.what();
  }
}

TEST(QueryWorkload, PrmStarNeighbourCount) {
  // k = ceil(e (1 + 1/3) ln n): n = 13 -> ceil(9.30) = 10; 512 -> ceil(22.61) = 23; 2 -> 3.
  EXPECT_EQ(prmStarNeighbours(13), 10u);
  EXPECT_EQ(prmStarNeighbours(512), 23u);
  EXPECT_EQ(prmStarNeighbours(2), 3u);
  EXPECT_EQ(prmStarNeighbours(1), 1u);
}

TEST(QueryWorkload, NearestNeighbourLegsGoToOneOfTheKNearest) {
  // 40 scattered candidates in a 10 x 10 m square: with k = 3 every coordinate lies on a segment
  // from a candidate to one of its 3 nearest others; with any candidate as the next, many do not.
  SplitMix64 rng(99);
  std::vector<Vec3> w;
  for (int i = 0; i < 40; ++i)
    w.push_back({10.0f * rng.uniform(), 10.0f * rng.uniform(), 1.0f});
  const std::size_t k = 3;
  std::vector<std::pair<std::size_t, std::size_t>> allowed;
  for (std::size_t a = 0; a < w.size(); ++a) {
    std::vector<std::pair<float, std::size_t>> d;
    for (std::size_t b = 0; b < w.size(); ++b)
      if (b != a) d.emplace_back(dot(w[b] - w[a], w[b] - w[a]), b);
    std::sort(d.begin(), d.end());
    for (std::size_t j = 0; j < k; ++j)
      allowed.emplace_back(a, d[j].second);
  }
  auto offRoadmap = [&](const std::vector<Vec3>& q) {
    std::size_t off = 0;
    for (const Vec3& x : q) {
      bool on = false;
      for (const auto& [a, b] : allowed)
        on = on || segmentDistance(x, w[a], w[b]) < 1e-4f;
      off += !on;
    }
    return off;
  };
  const auto q = trajectoryQueries(w, 4000, {3, 0.1f, 0.0f, static_cast<std::uint32_t>(k)});
  ASSERT_EQ(q.size(), 4000u);
  for (std::size_t i = 1; i < q.size(); ++i)
    ASSERT_LE(norm(q[i] - q[i - 1]), 0.1001f);
  EXPECT_EQ(offRoadmap(q), 0u);
  EXPECT_GT(offRoadmap(trajectoryQueries(w, 4000, {3, 0.1f, 0.0f, kAnyWaypoint})), 1000u);
  // The default is PRM*'s k (ceil(e 4/3 ln 40) = 14): other paths than k = 3 and than any.
  const auto prm = trajectoryQueries(w, 4000, {3, 0.1f});
  EXPECT_TRUE(prm == trajectoryQueries(w, 4000, {3, 0.1f, 0.0f, prmStarNeighbours(40)}));
  EXPECT_EQ(prmStarNeighbours(40), 14u);
  EXPECT_FALSE(prm == q);
}

TEST(QueryWorkload, CountsAboveTheLimitAreRefusedBeforeAllocating) {
  const Box3 box{{0, 0, 0}, {1, 1, 1}};
  const std::vector<Vec3> w = {{0, 0, 0}, {1, 1, 1}};
  // 4e9 coordinates would be 48 GB: refused at once, whatever the mode.
  EXPECT_THROW(trajectoryQueries(box, 4'000'000'000ull), InputError);
  EXPECT_THROW(trajectoryQueries(std::span<const Vec3>(w), kMaxQueryCoordinates + 1), InputError);
  EXPECT_EQ(trajectoryQueries(box, 1000).size(), 1000u);
}

TEST(QueryWorkload, KeepGoingStopsALongGenerationEarly) {
  const Box3 box{{0, 0, 0}, {10, 10, 10}};
  const std::vector<Vec3> w = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};
  int calls = 0;
  const KeepGoing stop_at_second_call = [&calls] { return ++calls < 2; };
  const std::vector<Vec3> b = trajectoryQueries(box, kMaxQueryCoordinates, {}, stop_at_second_call);
  EXPECT_EQ(calls, 2);
  EXPECT_GT(b.size(), 0u);
  EXPECT_LT(b.size(), kMaxQueryCoordinates);
  // The prefix is the same workload as without the callback.
  const std::vector<Vec3> full = trajectoryQueries(box, b.size());
  ASSERT_EQ(full.size(), b.size());
  EXPECT_EQ(full.back().x, b.back().x);
  calls = 0;
  const std::vector<Vec3> p =
      trajectoryQueries(std::span<const Vec3>(w), kMaxQueryCoordinates, {}, stop_at_second_call);
  EXPECT_EQ(calls, 2);
  EXPECT_LT(p.size(), kMaxQueryCoordinates);
}
