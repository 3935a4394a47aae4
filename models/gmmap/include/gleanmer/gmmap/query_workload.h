#pragma once
// Deterministic query workload: coordinates along piecewise-linear trajectories through a region
// (the paper's navigation use: a device queries the occupancy along the path it plans to take,
// so successive coordinates are close together). Seeded; the same (region, count, seed, step)
// gives the same coordinates on every host and in the VP.
//
// Algorithm: a 64-bit SplitMix generator; a uniform float in [0, 1) is (next() >> 40) * 2^-24.
// The walk starts at a uniform point of the region; it repeatedly draws a waypoint uniformly in
// the region and emits points every `step` metres along the straight segment from the current
// position towards it (the waypoint itself is not emitted; the next segment starts there).
//
// Waypoint mode (the navigation-like workload, decision 0024): instead of a box, a list
// of waypoint candidates (e.g. points in the map's observed free space, scenarios::
// sampleExploredWaypoints). The walk starts at a candidate drawn uniformly; each next waypoint is
// another candidate drawn uniformly among the k candidates nearest to the current one (distance
// ties broken by index; k from `nearest`, PRM*'s rule by default), or, with max_leg_m > 0, among
// the candidates within max_leg_m of the current one (any candidate if none is that close). The
// nearest-neighbour legs are a roadmap's edges (decision 0024): a planned path hops between nearby
// points of explored free space instead of cutting straight across the map through furniture and
// unobserved pockets (cost: O(n log k) per leg, a scan of the n candidates; fine for the
// hundreds to thousands of candidates a workload uses). Points are emitted every
// `step` metres from the current waypoint towards the next, ceil(length / step) of them (the
// last less than a step before the next waypoint, where the next segment starts). Successive
// coordinates are therefore never more than `step` apart, and every coordinate lies on a segment
// between two candidates.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "gleanmer/gmmap/math3.h"

namespace gleanmer::gmmap {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), 24 random bits.
  float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }

 private:
  std::uint64_t state_;
};

struct TrajectoryQueryParams {
  std::uint64_t seed = 1;
  float step_m = 0.1f;     // spacing of successive coordinates
  float max_leg_m = 0.0f;  // waypoint mode: prefer next waypoints this close (0 = any)
  // Waypoint mode without max_leg_m: the next waypoint is one of the k candidates nearest to the
  // current one (a k-nearest roadmap, decision 0024). nearest = 0: PRM*'s k(n) =
  // ceil(e (1 + 1/3) ln n) for n candidates in 3D (prmStarNeighbours); nearest = K: K; K >= n - 1
  // (kAnyWaypoint): any other candidate.
  std::uint32_t nearest = 0;
};
inline constexpr std::uint32_t kAnyWaypoint = 0xFFFFFFFFu;
// PRM*'s connection count for n candidates in 3D (Karaman and Frazzoli 2011): the smallest k with
// k >= e (1 + 1/d) ln n, d = 3; at least 1.
std::uint32_t prmStarNeighbours(std::size_t n);

// The most coordinates one workload may have (120 MB of Vec3): both overloads refuse a larger
// count with InputError before allocating.
inline constexpr std::size_t kMaxQueryCoordinates = 10'000'000;

// Called now and then (every 1024 legs) during a long generation; returning false stops it
// early with the coordinates made so far (a caller's host-time limit).
using KeepGoing = std::function<bool()>;

// `count` coordinates inside `region` (a non-empty box). Throws InputError for an empty or
// non-finite region, a step <= 0 or a count above kMaxQueryCoordinates.
std::vector<Vec3> trajectoryQueries(const Box3& region, std::size_t count,
                                    const TrajectoryQueryParams& params = {},
                                    const KeepGoing& keep_going = {});

// `count` coordinates along paths between `waypoints` (at least one, all finite; a span, so a
// braced box literal still selects the box overload). Throws
// InputError for an empty list, a non-finite waypoint, a step <= 0 or a negative max_leg_m.
std::vector<Vec3> trajectoryQueries(std::span<const Vec3> waypoints, std::size_t count,
                                    const TrajectoryQueryParams& params = {},
                                    const KeepGoing& keep_going = {});

}  // namespace gleanmer::gmmap
