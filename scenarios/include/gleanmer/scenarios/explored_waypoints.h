#pragma once
// Waypoint candidates in a source's observed free space, for the navigation-like query workload
// (gmmap::trajectoryQueries with waypoints, decision 0024): a device plans its paths through
// space its sensor has seen to be free, so the workload's waypoints lie on measured rays.
//
// Algorithm (deterministic, seeded; gmmap::SplitMix64): `frames` frame indices are drawn
// uniformly (duplicates merged, sorted); waypoint k uses the k-th of them round robin, a pixel
// drawn uniformly among those with a valid depth d (0 < d <= max_depth, the depths the mapper
// integrates), and the point at a fraction f, uniform in [min_fraction, max_fraction), of the way
// from the camera centre to the pixel's measured endpoint. Every waypoint is thus in free space
// that one frame observed, some close to the surface it measured (f near 1).

#include <cstdint>
#include <vector>

#include "gleanmer/gmmap/math3.h"
#include "gleanmer/scenarios/frame_source.h"

namespace gleanmer::scenarios {

struct WaypointSampling {
  int frames = 32;             // distinct frames rendered / loaded (at most the source's)
  float min_fraction = 0.0f;   // of the camera-to-endpoint distance
  float max_fraction = 1.0f;   // (exclusive)
  float max_depth = 0.0f;      // valid depth limit; 0 = the source's params().max_depth
  int max_pixel_draws = 4096;  // per waypoint before its frame counts as empty
  // The fraction is cbrt(u) scaled to [min, max) instead of u: uniform in the volume of the
  // observed view cone (its cross-section grows with r^2) rather than in distance along the ray,
  // which crowds waypoints around the camera (decision 0024).
  bool volume_uniform = true;
};

// `count` waypoints. Throws InputError if the source has no frame, or none of the chosen frames
// has a valid pixel; std::invalid_argument for bad options (fractions outside [0, 1], min >
// max, frames < 1).
std::vector<gmmap::Vec3> sampleExploredWaypoints(const FrameSource& src, std::size_t count,
                                                 std::uint64_t seed,
                                                 const WaypointSampling& opts = {});

}  // namespace gleanmer::scenarios
