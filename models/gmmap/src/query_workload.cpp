#include "gleanmer/gmmap/query_workload.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "gleanmer/gmmap/errors.h"

namespace gleanmer::gmmap {

namespace {

Vec3 uniformPoint(SplitMix64& rng, const Box3& r) {
  const float ux = rng.uniform();
  const float uy = rng.uniform();
  const float uz = rng.uniform();
  return {r.lo.x + ux * (r.hi.x - r.lo.x), r.lo.y + uy * (r.hi.y - r.lo.y),
          r.lo.z + uz * (r.hi.z - r.lo.z)};
}

bool stillGoing(const KeepGoing& keep_going, std::uint32_t& legs) {
  return !keep_going || (++legs & 1023u) != 0 || keep_going();
}

// Before anything is allocated: the count sizes the output.
void checkCount(std::size_t count) {
  if (count > kMaxQueryCoordinates) {
    throw InputError("query coordinates: " + std::to_string(count) + " is more than the limit " +
                     std::to_string(kMaxQueryCoordinates));
  }
}

}  // namespace

std::vector<Vec3> trajectoryQueries(const Box3& region, std::size_t count,
                                    const TrajectoryQueryParams& params,
                                    const KeepGoing& keep_going) {
  checkCount(count);
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(region.lo[a]) || !std::isfinite(region.hi[a]) ||
        !(region.hi[a] >= region.lo[a])) {
      throw InputError("query region is empty or not finite");
    }
  }
  if (!(params.step_m > 0.0f) || !std::isfinite(params.step_m)) {
    throw InputError("query step must be finite and > 0");
  }
  std::vector<Vec3> out;
  out.reserve(count);
  SplitMix64 rng(params.seed);
  Vec3 cur = uniformPoint(rng, region);
  int degenerate = 0;
  std::uint32_t legs = 0;
  while (out.size() < count) {
    if (!stillGoing(keep_going, legs)) break;
    const Vec3 target = uniformPoint(rng, region);
    const Vec3 d = target - cur;
    const float len = norm(d);
    if (!(len > params.step_m)) {
      // Too short a segment: emit the current point once and move on (a region smaller than the
      // step still yields coordinates).
      if (++degenerate > 8) {
        out.push_back(cur);
        degenerate = 0;
      }
      cur = target;
      continue;
    }
    degenerate = 0;
    const Vec3 dir = d / len;
    const int steps = static_cast<int>(len / params.step_m);
    for (int i = 0; i < steps && out.size() < count; ++i) {
      const float t = static_cast<float>(i) * params.step_m;
      out.push_back(cur + t * dir);
    }
    cur = target;
  }
  return out;
}

namespace {

// Index of a uniform draw in [0, n) (n >= 1) from a 24-bit uniform.
std::size_t uniformIndex(SplitMix64& rng, std::size_t n) {
  const auto i =
      static_cast<std::size_t>(static_cast<double>(rng.uniform()) * static_cast<double>(n));
  return i < n ? i : n - 1;
}

}  // namespace

std::uint32_t prmStarNeighbours(std::size_t n) {
  if (n < 2) return 1;
  // e (1 + 1/3) ln n in double; ceil.
  const double k = std::ceil(std::exp(1.0) * (4.0 / 3.0) * std::log(static_cast<double>(n)));
  return k < 1.0 ? 1u : static_cast<std::uint32_t>(k);
}

std::vector<Vec3> trajectoryQueries(std::span<const Vec3> waypoints, std::size_t count,
                                    const TrajectoryQueryParams& params,
                                    const KeepGoing& keep_going) {
  checkCount(count);
  if (waypoints.empty()) throw InputError("query waypoints: the list is empty");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Vec3& w = waypoints[i];
    if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z)) {
      throw InputError("query waypoint " + std::to_string(i) + " is not finite");
    }
  }
  if (!(params.step_m > 0.0f) || !std::isfinite(params.step_m)) {
    throw InputError("query step must be finite and > 0");
  }
  if (!(params.max_leg_m >= 0.0f) || !std::isfinite(params.max_leg_m)) {
    throw InputError("query max_leg_m must be finite and >= 0");
  }
  std::vector<Vec3> out;
  out.reserve(count);
  SplitMix64 rng(params.seed);
  const std::size_t n = waypoints.size();
  std::size_t cur_i = uniformIndex(rng, n);
  Vec3 cur = waypoints[cur_i];
  std::vector<std::size_t> near;
  std::vector<std::pair<float, std::size_t>> ranked;
  const std::size_t k_nearest = params.nearest == 0 ? prmStarNeighbours(n) : params.nearest;
  const float max_leg2 = params.max_leg_m * params.max_leg_m;
  int degenerate = 0;
  std::uint32_t legs = 0;
  while (out.size() < count) {
    if (!stillGoing(keep_going, legs)) break;
    // The next waypoint: another candidate (the same one only if there is no other).
    std::size_t next_i = cur_i;
    if (n > 1) {
      near.clear();
      if (params.max_leg_m > 0.0f) {
        for (std::size_t k = 0; k < n; ++k) {
          const Vec3 d = waypoints[k] - cur;
          if (k != cur_i && dot(d, d) <= max_leg2) near.push_back(k);
        }
      } else if (k_nearest < n - 1) {
        // The `nearest` closest other candidates (squared distance, then index).
        ranked.clear();
        for (std::size_t k = 0; k < n; ++k) {
          if (k == cur_i) continue;
          const Vec3 d = waypoints[k] - cur;
          ranked.emplace_back(dot(d, d), k);
        }
        std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(k_nearest),
                          ranked.end());
        for (std::size_t k = 0; k < k_nearest; ++k)
          near.push_back(ranked[k].second);
      }
      if (!near.empty()) {
        next_i = near[uniformIndex(rng, near.size())];
      } else {
        next_i = uniformIndex(rng, n - 1);
        if (next_i >= cur_i) ++next_i;  // skip the current one
      }
    }
    const Vec3 target = waypoints[next_i];
    const Vec3 d = target - cur;
    const float len = norm(d);
    if (!(len > 0.0f)) {
      // The same point again (duplicate candidates, or a single one): emit it now and then, so
      // a degenerate candidate set still yields coordinates.
      if (++degenerate > 8 || n == 1) {
        out.push_back(cur);
        degenerate = 0;
      }
      cur_i = next_i;
      continue;
    }
    degenerate = 0;
    // ceil: the last point is less than one step before the waypoint, where the next segment
    // starts, so no two successive coordinates are more than `step` apart.
    const Vec3 dir = d / len;
    const int steps = static_cast<int>(std::ceil(len / params.step_m));
    for (int i = 0; i < steps && out.size() < count; ++i) {
      const float t = static_cast<float>(i) * params.step_m;
      out.push_back(cur + t * dir);
    }
    cur = target;
    cur_i = next_i;
  }
  return out;
}

}  // namespace gleanmer::gmmap
