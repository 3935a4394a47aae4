#include "gleanmer/scenarios/coherent_ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cpu_features.h"
#include "primitive_packet_math.h"
#include "scene_hit.h"
#include "terrain_packet_math.h"

namespace gleanmer::scenarios {
namespace {

// Boxes closer than this to a bundle plane (m) are kept: guards against rounding in the plane
// normals of the corner rays.
constexpr float kPlaneTolerance = 1e-4f;

float boxDistance(const float lo[3], const float hi[3], const Eigen::Vector3f& p) {
  float s = 0.0f;
  for (int a = 0; a < 3; ++a) {
    const float d = std::max({lo[a] - p[a], 0.0f, p[a] - hi[a]});
    s += d * d;
  }
  return std::sqrt(s);
}

}  // namespace

CoherentRayCaster::CoherentRayCaster(const Scene& scene, const Eigen::Vector3f& origin,
                                     bool wide_lanes, bool avx512)
    : scene_(scene), origin_(origin) {
#if defined(GLEANMER_PACKET_AVX)
  wide_ = wide_lanes && detail::cpuHasAvx();
  avx512_ = wide_ && avx512 && detail::cpuHasAvx512();
#else
  (void)wide_lanes;
  (void)avx512;
#endif
  for (float h : scene_.planes_) {
    if (origin.z() <= h) inside_plane_ = true;
  }
  if (scene_.insideTerrain(origin)) inside_plane_ = true;
  below_terrain_ = scene_.belowTerrainBottom(origin);
  const std::size_t n = scene_.prims_.size();
  local_origin_.resize(n);
  dist_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Primitive& p = scene_.prims_[k];
    local_origin_[k] = p.kind == PrimitiveKind::kTerrainTile ? origin : p.localPoint(origin);
    const Eigen::AlignedBox3f& b = scene_.prim_bounds_[k];
    const float lo[3] = {b.min().x(), b.min().y(), b.min().z()};
    const float hi[3] = {b.max().x(), b.max().y(), b.max().z()};
    dist_[k] = boxDistance(lo, hi, origin);
  }
  // Once per origin rather than once per bundle that reaches the node.
  node_dist_.resize(scene_.bvh_.size());
  for (std::size_t i = 0; i < scene_.bvh_.size(); ++i)
    node_dist_[i] = boxDistance(scene_.bvh_[i].lo, scene_.bvh_[i].hi, origin);
  stack_.reserve(2 * kMaxBvhDepth + 2);
}

namespace {

// The side planes of the pyramid spanned by four corner directions, as inward unit normals.
int bundlePlanes(const Eigen::Vector3f (&corners)[4], Eigen::Vector3f (&normal)[4]) {
  const Eigen::Vector3f centre = corners[0] + corners[1] + corners[2] + corners[3];
  int planes = 0;
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector3f nrm = corners[k].cross(corners[(k + 1) % 4]);
    const float len = nrm.norm();
    if (!(len > 1e-12f)) continue;  // degenerate side (a one-pixel-wide bundle): no culling
    nrm /= len;
    if (nrm.dot(centre) < 0.0f) nrm = -nrm;
    normal[planes++] = nrm;
  }
  return planes;
}

// The bundle's side planes, for insidePlanes; with SSE2, plane k in lane k.
struct BundlePlanes {
  Eigen::Vector3f normal[4];
  int planes = 0;
#if defined(__SSE2__)
  __m128 n[3];             // normal component a of every plane
  __m128 non_negative[3];  // n[a] >= 0
  __m128 used;             // lanes below `planes`
#endif
  explicit BundlePlanes(const Eigen::Vector3f (&corners)[4]);
};

// Box (relative to the origin) not entirely outside one of the planes.
bool insidePlanes(const BundlePlanes& b, const float lo[3], const float hi[3]) {
#if defined(__SSE2__)
  // Every plane's sum at once, in the scalar order ((0 + n0 x0) + n1 x1) + n2 x2.
  __m128 s = _mm_setzero_ps();
  for (int a = 0; a < 3; ++a) {
    const __m128 x = detail::select4(b.non_negative[a], _mm_set1_ps(hi[a]), _mm_set1_ps(lo[a]));
    s = _mm_add_ps(s, _mm_mul_ps(b.n[a], x));
  }
  return _mm_movemask_ps(_mm_and_ps(b.used, _mm_cmplt_ps(s, _mm_set1_ps(-kPlaneTolerance)))) == 0;
#else
  for (int k = 0; k < b.planes; ++k) {
    const Eigen::Vector3f& nrm = b.normal[k];
    float s = 0.0f;
    for (int a = 0; a < 3; ++a)
      s += nrm[a] * (nrm[a] >= 0.0f ? hi[a] : lo[a]);
    if (s < -kPlaneTolerance) return false;
  }
  return true;
#endif
}

BundlePlanes::BundlePlanes(const Eigen::Vector3f (&corners)[4]) {
  planes = bundlePlanes(corners, normal);
#if defined(__SSE2__)
  alignas(16) float c[3][4] = {};
  alignas(16) std::int32_t u[4] = {};
  for (int k = 0; k < planes; ++k) {
    for (int a = 0; a < 3; ++a)
      c[a][k] = normal[k][a];
    u[k] = -1;
  }
  for (int a = 0; a < 3; ++a) {
    n[a] = _mm_load_ps(c[a]);
    non_negative[a] = _mm_cmpge_ps(n[a], _mm_setzero_ps());
  }
  used = _mm_castsi128_ps(_mm_load_si128(reinterpret_cast<const __m128i*>(u)));
#endif
}

}  // namespace

void CoherentRayCaster::setBundle(const Eigen::Vector3f (&corners)[4], float max_range) {
  candidates_.clear();
  if (scene_.bvh_.empty() || inside_plane_) return;
  const BundlePlanes planes(corners);
  auto visible = [&](float dist, const float lo_w[3], const float hi_w[3], float lo[3],
                     float hi[3]) {
    if (!(dist <= max_range)) return false;
    for (int a = 0; a < 3; ++a) {
      lo[a] = lo_w[a] - origin_[a];
      hi[a] = hi_w[a] - origin_[a];
    }
    return insidePlanes(planes, lo, hi);
  };
  stack_.clear();
  stack_.push_back(0);
  const auto& nodes = scene_.bvh_;
  float lo[3], hi[3];
  while (!stack_.empty()) {
    const std::uint32_t ni = stack_.back();
    stack_.pop_back();
    const BvhNode& n = nodes[ni];
    if (!visible(node_dist_[ni], n.lo, n.hi, lo, hi)) continue;
    if (n.count == 0) {
      stack_.push_back(n.next);
      stack_.push_back(ni + 1);
      continue;
    }
    for (std::uint32_t k = n.next; k < n.next + n.count; ++k) {
      const Eigen::AlignedBox3f& b = scene_.prim_bounds_[k];
      const float lo_w[3] = {b.min().x(), b.min().y(), b.min().z()};
      const float hi_w[3] = {b.max().x(), b.max().y(), b.max().z()};
      if (visible(dist_[k], lo_w, hi_w, lo, hi)) {
        Candidate c{dist_[k], k, {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
        candidates_.push_back(c);
      }
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    return a.dist < b.dist || (a.dist == b.dist && a.index < b.index);
  });
}

bool CoherentRayCaster::castInto(const Eigen::Vector3f& dir, float max_range, std::uint32_t& hint,
                                 std::uint32_t* hit_primitive, float& t_hit) const {
  if (hit_primitive) *hit_primitive = kNoPrimitive;
  if (inside_plane_) {
    t_hit = 0.0f;
    return true;
  }
  // Same bookkeeping as Scene::castRayHinted, so the minimum found is the same float.
  const float limit = detail::nextUp(max_range);
  float t_best = limit;
  for (float h : scene_.planes_) {
    if (dir.z() < 0.0f) {
      const float t = (h - origin_.z()) / dir.z();
      if (t < t_best) t_best = t;
    }
  }
  if (below_terrain_) t_best = scene_.terrainUnderside(origin_, dir, t_best);
  const Eigen::Vector3f inv = safeInverse(dir);
  bool hit_prim = false;
  std::uint32_t hit_index = 0;
  float t;
  const std::size_t n = scene_.prims_.size();
  if (hint < n && scene_.hitPrimitive(hint, origin_, dir, inv, local_origin_[hint], t_best, t)) {
    t_best = t;
    hit_prim = true;
    hit_index = hint;
  }
  for (const Candidate& c : candidates_) {
    if (c.dist >= t_best) break;  // this and every later candidate can only be hit farther
    if (c.index == hint) continue;
    // Cheap rejection by the bounds before the exact test.
    float t0 = 0.0f;
    float t1 = t_best;
    for (int a = 0; a < 3; ++a) {
      float lo = c.lo[a] * inv[a];
      float hi = c.hi[a] * inv[a];
      if (lo > hi) std::swap(lo, hi);
      t0 = lo > t0 ? lo : t0;
      t1 = hi < t1 ? hi : t1;
    }
    if (t0 > t1) continue;
    if (scene_.hitPrimitive(c.index, origin_, dir, inv, local_origin_[c.index], t_best, t)) {
      t_best = t;
      hit_prim = true;
      hit_index = c.index;
    }
  }
  if (hit_prim) {
    hint = hit_index;
    if (hit_primitive && t_best < limit) *hit_primitive = hit_index;
  }
  t_hit = t_best;
  return t_best < limit;
}

void CoherentRayCaster::resolveRays(Packet& packet, std::uint32_t walk_hint, const float* best,
                                    const std::uint32_t* index, int any, int hint_hits,
                                    const float* start, const float* limit,
                                    std::uint32_t& hint) const {
  // With its own hint B other than the walk's hint A, castInto tests B first, then the
  // candidates in order, keeping a hit only if strictly nearer; a bounds test that passes at one
  // bound passes at any higher one. So the walk's result is castInto's where (decision 0086):
  // - the walk found B: nothing passes the bounds tests nearer, up to B's distance;
  // - B is hit at or before the walk's distance: B, by the same argument;
  // - B is not hit before the start, and neither was A when the walk tested it first: both test
  //   the same candidates with the same bounds.
  // Where the walk found A, which may have won a tie as the walk's hint, retie follows castInto.
  std::uint32_t own = hint;
  for (int i = 0; i < Packet::kRays; ++i) {
    const bool hit_prim = (any >> i) & 1;
    if (own != walk_hint && !(hit_prim && index[i] == own)) {
      const Eigen::Vector3f dir = packet.direction(i);
      float t = best[i];
      std::uint32_t prim = kNoPrimitive;
      bool known = false;
      if (hit_prim && index[i] == walk_hint) {
        known = retie(dir, start[i], own, walk_hint, t, prim);
      } else {
        float t_own;
        if (scene_.hitPrimitive(own, origin_, dir, safeInverse(dir), local_origin_[own], start[i],
                                t_own)) {
          if (t_own <= t) {
            t = t_own;
            prim = own;
            known = true;
          }
        } else if (!((hint_hits >> i) & 1)) {
          prim = hit_prim ? index[i] : kNoPrimitive;
          known = true;
        }
      }
      if (!known) {
        packet.hit[i] = castInto(dir, packet.max_range[i], own, &packet.primitive[i], packet.t[i]);
        continue;
      }
      packet.t[i] = t;
      packet.hit[i] = t < limit[i];
      packet.primitive[i] = packet.hit[i] ? prim : kNoPrimitive;
      if (prim != kNoPrimitive) own = prim;
      continue;
    }
    packet.t[i] = best[i];
    packet.hit[i] = best[i] < limit[i];
    packet.primitive[i] = hit_prim && best[i] < limit[i] ? index[i] : kNoPrimitive;
    if (hit_prim) own = index[i];
  }
  hint = own;
}

bool CoherentRayCaster::retie(const Eigen::Vector3f& dir, float start, std::uint32_t hint,
                              std::uint32_t walk_hint, float& t,
                              std::uint32_t& primitive) const {
  // castInto's bound falls from `start` and stays above t until something is hit at or before
  // t. Its outcome up to walk_hint is then decided by which primitives are hit at or before t
  // (a test with the bound just past t) and pass its bounds tests: those that pass them at that
  // bound pass them at any higher one; those that fail them at `start` fail them at any lower
  // one; in between only castInto can tell.
  const float past = detail::nextUp(t);
  const Eigen::Vector3f inv = safeInverse(dir);
  float t_hit;
  if (scene_.hitPrimitive(hint, origin_, dir, inv, local_origin_[hint], past, t_hit)) {
    t = t_hit;
    primitive = hint;
    return true;
  }
  for (const Candidate& c : candidates_) {
    // castInto stops at the first candidate with dist >= its bound (past or more); walk_hint,
    // no nearer than this one, would fail its bounds test at past.
    if (!(c.dist < past)) return false;
    if (c.index == hint) continue;
    // castInto's rejection by the bounds at bound b (c.dist < b here) is t0 > min(t1, b).
    float t0 = 0.0f;
    float t1 = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) {
      float lo = c.lo[a] * inv[a];
      float hi = c.hi[a] * inv[a];
      if (lo > hi) std::swap(lo, hi);
      t0 = lo > t0 ? lo : t0;
      t1 = hi < t1 ? hi : t1;
    }
    const bool passes_past = !(t0 > t1) && !(t0 > past);
    if (c.index == walk_hint) {
      if (!passes_past) return false;
      primitive = walk_hint;  // hit at t (the walk's test), where castInto's bound is above t
      return true;
    }
    if (t0 > t1 || t0 > start) continue;  // rejected at start, so at any lower bound
    if (!scene_.hitPrimitive(c.index, origin_, dir, inv, local_origin_[c.index], past, t_hit))
      continue;  // not hit at or before t: it may only lower castInto's bound, not below t
    if (!passes_past || t_hit < t) return false;
    primitive = c.index;  // hit at t before walk_hint: a tie walk_hint cannot break
    t = t_hit;
    return true;
  }
  return false;
}

template <int kLanes>
void CoherentRayCaster::hitOneByOne(std::uint32_t k, const Packet& packet, int first, int mask,
                                    const float (&inv)[3][kLanes], float (&t)[kLanes],
                                    std::int32_t (&hit)[kLanes]) const {
  for (int i = 0; i < kLanes; ++i) {
    float ti;
    hit[i] =
        ((mask >> i) & 1) && scene_.hitPrimitive(k, origin_, packet.direction(first + i),
                                                 Eigen::Vector3f(inv[0][i], inv[1][i], inv[2][i]),
                                                 local_origin_[k], t[i], ti)
            ? -1
            : 0;
    if (hit[i]) t[i] = ti;
  }
}

void CoherentRayCaster::packetStart(const Packet& packet, float (&limit)[Packet::kRays],
                                    float (&start)[Packet::kRays]) const {
  constexpr int kRays = Packet::kRays;
  for (int i = 0; i < kRays; ++i)
    limit[i] = detail::nextUp(packet.max_range[i]);
  std::copy(limit, limit + kRays, start);
  if (!scene_.planes_.empty() || below_terrain_) {
    for (int i = 0; i < kRays; ++i) {
      const Eigen::Vector3f dir = packet.direction(i);
      float t_best = limit[i];
      for (float hp : scene_.planes_) {
        if (dir.z() < 0.0f) {
          const float t = (hp - origin_.z()) / dir.z();
          if (t < t_best) t_best = t;
        }
      }
      if (below_terrain_) t_best = scene_.terrainUnderside(origin_, dir, t_best);
      start[i] = t_best;
    }
  }
}

void CoherentRayCaster::castPacket(Packet& packet, std::uint32_t& hint) const {
  constexpr int kRays = Packet::kRays;
  packet.sole = kNoPrimitive;
#if defined(__SSE2__)
  constexpr int kGroups = kRays / 4;  // groups of four SSE2 lanes
  if (inside_plane_) {
    for (int i = 0; i < kRays; ++i) {
      packet.hit[i] = true;
      packet.t[i] = 0.0f;
      packet.primitive[i] = kNoPrimitive;
    }
    return;
  }
#if defined(GLEANMER_PACKET_AVX)
  if (wide_) {
    castPacketWide(packet, hint);
    return;
  }
#endif
  const std::size_t n = scene_.prims_.size();
  detail::Rays4 rays[kGroups];
  for (int g = 0; g < kGroups; ++g) {
    for (int a = 0; a < 3; ++a) {
      rays[g].d[a] = _mm_load_ps(packet.dir[a] + 4 * g);
      rays[g].inv[a] = detail::safeInverse4(rays[g].d[a]);
    }
  }
  alignas(32) float limit[kRays];
  alignas(32) float start[kRays];  // the distance to beat: the range, or a ground plane's
  packetStart(packet, limit, start);
  // One walk over the candidates for all rays with hint h: each ray's nearest distance in
  // `best`, whether it hit a primitive (bit i of `any`) and which (`index`).
  alignas(32) float best[kRays];
  alignas(32) std::uint32_t index[kRays];
  int any = 0;
  auto pass = [&](const std::uint32_t h) {
    __m128 t_best[kGroups];
    __m128 hit_any[kGroups];
    __m128i hit_index[kGroups];
    for (int g = 0; g < kGroups; ++g) {
      t_best[g] = _mm_load_ps(start + 4 * g);
      hit_any[g] = _mm_setzero_ps();
      hit_index[g] = _mm_setzero_si128();
    }
    // Primitive k against the lanes in `active`: the scalar test's strict t < t_best per lane.
    auto test = [&](std::uint32_t k, const __m128(&active)[kGroups]) {
      const Primitive& p = scene_.prims_[k];
      const bool lanes = detail::hasLaneForm(p.kind);
      const __m128i k_index = _mm_set1_epi32(static_cast<int>(k));
      for (int g = 0; g < kGroups; ++g) {
        const int mask = _mm_movemask_ps(active[g]);
        if (mask == 0) continue;
        __m128 t;
        __m128 hit;
        if (lanes) {
          hit = _mm_and_ps(active[g],
                           detail::hitCanonical4(p, local_origin_[k], rays[g], t_best[g], t));
        } else if (p.kind == PrimitiveKind::kTerrainTile) {
          const auto field = static_cast<std::size_t>(p.field);
          hit = detail::hitTerrainTile4(scene_.fields_[field], scene_.field_inv_cell_[field], p,
                                        origin_, rays[g], t_best[g], active[g], t);
        } else {
          alignas(16) float tl[4];
          alignas(16) std::int32_t hl[4];
          alignas(16) float inv[3][4];
          _mm_store_ps(tl, t_best[g]);
          for (int a = 0; a < 3; ++a)
            _mm_store_ps(inv[a], rays[g].inv[a]);
          hitOneByOne(k, packet, 4 * g, mask, inv, tl, hl);
          t = _mm_load_ps(tl);
          hit = _mm_castsi128_ps(_mm_load_si128(reinterpret_cast<const __m128i*>(hl)));
        }
        t_best[g] = detail::select4(hit, t, t_best[g]);
        const __m128i hit_i = _mm_castps_si128(hit);
        hit_index[g] =
            _mm_or_si128(_mm_and_si128(hit_i, k_index), _mm_andnot_si128(hit_i, hit_index[g]));
        hit_any[g] = _mm_or_ps(hit_any[g], hit);
      }
    };
    __m128 active[kGroups];
    if (h < n) {
      for (int g = 0; g < kGroups; ++g)
        active[g] = _mm_castsi128_ps(_mm_set1_epi32(-1));
      test(h, active);
    }
    const __m128 zero = _mm_setzero_ps();
    for (const Candidate& c : candidates_) {
      // castInto stops at the first candidate with dist >= t_best; the list is sorted by dist and
      // t_best only falls, so a lane once stopped stays stopped.
      const __m128 dist = _mm_set1_ps(c.dist);
      int live = 0;
      for (int g = 0; g < kGroups; ++g) {
        active[g] = _mm_cmplt_ps(dist, t_best[g]);
        live |= _mm_movemask_ps(active[g]);
      }
      if (live == 0) break;
      if (c.index == h) continue;
      // castInto's rejection by the bounds, per lane (lo > t0 ? lo : t0 is maxps(lo, t0)).
      const __m128 lo_a[3] = {_mm_set1_ps(c.lo[0]), _mm_set1_ps(c.lo[1]), _mm_set1_ps(c.lo[2])};
      const __m128 hi_a[3] = {_mm_set1_ps(c.hi[0]), _mm_set1_ps(c.hi[1]), _mm_set1_ps(c.hi[2])};
      live = 0;
      for (int g = 0; g < kGroups; ++g) {
        __m128 t0 = zero;
        __m128 t1 = t_best[g];
        for (int a = 0; a < 3; ++a) {
          const __m128 lo = _mm_mul_ps(lo_a[a], rays[g].inv[a]);
          const __m128 hi = _mm_mul_ps(hi_a[a], rays[g].inv[a]);
          t0 = _mm_max_ps(_mm_min_ps(hi, lo), t0);
          t1 = _mm_min_ps(_mm_max_ps(lo, hi), t1);
        }
        active[g] = _mm_andnot_ps(_mm_cmpgt_ps(t0, t1), active[g]);
        live |= _mm_movemask_ps(active[g]);
      }
      if (live == 0) continue;
      test(c.index, active);
    }
    any = 0;
    for (int g = 0; g < kGroups; ++g) {
      _mm_store_ps(best + 4 * g, t_best[g]);
      _mm_store_si128(reinterpret_cast<__m128i*>(index + 4 * g), hit_index[g]);
      any |= _mm_movemask_ps(hit_any[g]) << (4 * g);
    }
  };
  // Ray i's own hint is what ray i - 1 leaves. Where it differs from the hint of the pass (ray
  // i - 1 hit another primitive), rays i.. are cast again with it: in another pass while several
  // are left, else alone.
  std::uint32_t pass_hint = hint;
  pass(pass_hint);
  std::uint32_t own_hint = pass_hint;
  for (int i = 0; i < kRays; ++i) {
    if (own_hint != pass_hint) {
      if (kRays - i > 2) {
        pass_hint = own_hint;
        pass(pass_hint);
      } else {
        packet.hit[i] = castInto(packet.direction(i), packet.max_range[i], own_hint,
                                 &packet.primitive[i], packet.t[i]);
        continue;
      }
    }
    const bool hit_prim = (any >> i) & 1;
    packet.t[i] = best[i];
    packet.hit[i] = best[i] < limit[i];
    packet.primitive[i] = hit_prim && best[i] < limit[i] ? index[i] : kNoPrimitive;
    if (hit_prim) own_hint = index[i];
  }
  hint = own_hint;
#else
  for (int i = 0; i < kRays; ++i) {
    packet.hit[i] =
        castInto(packet.direction(i), packet.max_range[i], hint, &packet.primitive[i], packet.t[i]);
  }
#endif
}

#if defined(GLEANMER_PACKET_AVX)
namespace {

// Lanes 4 g .. 4 g + 3 of x.
__attribute__((target("avx"), always_inline)) inline __m128 half(__m256 x, int g) {
  return g == 0 ? _mm256_castps256_ps128(x) : _mm256_extractf128_ps(x, 1);
}

// Bits 0-7 of `bits` as eight bools (bytes 1 or 0), stored at once (eight byte stores from a
// loop over the bits were 8 % of a room frame's walk).
__attribute__((target("avx"), always_inline)) inline void storeBools8(int bits, bool* out) {
  const __m128i select = _mm_setr_epi8(1, 2, 4, 8, 16, 32, 64, -128, 0, 0, 0, 0, 0, 0, 0, 0);
  const __m128i set = _mm_and_si128(_mm_set1_epi8(static_cast<char>(bits)), select);
  const __m128i ones = _mm_and_si128(_mm_cmpeq_epi8(set, select), _mm_set1_epi8(1));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out), ones);
}

}  // namespace

// castPacketsWide for AVX, and castPacketsWideAvx512 for CPUs with AVX-512 (F and VL): the same
// code, whose state (two packets' rays, bounds and results) fits the 32 registers of the EVEX
// encoding but not the 16 of AVX. No FMA in either (-ffp-contract=off).
#define GLEANMER_WALK_NAME castPacketsWide
#define GLEANMER_WALK_TARGET "avx"
#define GLEANMER_WALK_ZMM 0
#include "coherent_packet_walk.inc"
#undef GLEANMER_WALK_NAME
#undef GLEANMER_WALK_TARGET
#undef GLEANMER_WALK_ZMM
// GCC 12's 512-bit intrinsics pass an undefined register as their unused merge source, which
// its -Wuninitialized reports at every use; the code below has no uninitialised value.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
namespace detail {
// Two packets' eight lanes as one register of sixteen (the first packet in the low half).
__attribute__((target("avx,avx2,avx512f,avx512vl"), always_inline)) inline __m512 packetPair16(
    __m256 first, __m256 second) {
  return _mm512_castpd_ps(_mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_castps_pd(first)),
                                             _mm256_castps_pd(second), 1));
}
}  // namespace detail
#define GLEANMER_WALK_NAME castPacketsWideAvx512
#define GLEANMER_WALK_TARGET "avx,avx2,avx512f,avx512vl"
#define GLEANMER_WALK_ZMM 1
#include "coherent_packet_walk.inc"
#undef GLEANMER_WALK_NAME
#undef GLEANMER_WALK_TARGET
#undef GLEANMER_WALK_ZMM
#pragma GCC diagnostic pop

__attribute__((target("avx"))) void CoherentRayCaster::castPacketWide(Packet& packet,
                                                                      std::uint32_t& hint) const {
  Packet* const packets[1] = {&packet};
  if (avx512_) {
    castPacketsWideAvx512<1>(packets, hint);
  } else {
    castPacketsWide<1>(packets, hint);
  }
}

__attribute__((target("avx"))) void CoherentRayCaster::castPackets(Packet& first, Packet& second,
                                                                   std::uint32_t& hint) const {
  if (!wide_ || inside_plane_) {
    castPacket(first, hint);
    castPacket(second, hint);
    return;
  }
  Packet* const packets[2] = {&first, &second};
  if (avx512_) {
    castPacketsWideAvx512<2>(packets, hint);
  } else {
    castPacketsWide<2>(packets, hint);
  }
}
#else
void CoherentRayCaster::castPacketWide(Packet& packet, std::uint32_t& hint) const {
  castPacket(packet, hint);  // not reached: wide_ is false without the AVX build
}

void CoherentRayCaster::castPackets(Packet& first, Packet& second, std::uint32_t& hint) const {
  castPacket(first, hint);
  castPacket(second, hint);
}
#endif

}  // namespace gleanmer::scenarios
