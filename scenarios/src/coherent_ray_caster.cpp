#include "gleanmer/scenarios/coherent_ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
                                     bool wide_lanes)
    : scene_(scene), origin_(origin) {
#if defined(GLEANMER_PACKET_AVX)
  static const bool has_avx = __builtin_cpu_supports("avx");
  wide_ = wide_lanes && has_avx;
#else
  (void)wide_lanes;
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
  auto visible = [&](const float lo_w[3], const float hi_w[3], float lo[3], float hi[3]) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = lo_w[a] - origin_[a];
      hi[a] = hi_w[a] - origin_[a];
    }
    return boxDistance(lo_w, hi_w, origin_) <= max_range && insidePlanes(planes, lo, hi);
  };
  stack_.clear();
  stack_.push_back(0);
  const auto& nodes = scene_.bvh_;
  float lo[3], hi[3];
  while (!stack_.empty()) {
    const std::uint32_t ni = stack_.back();
    stack_.pop_back();
    const BvhNode& n = nodes[ni];
    if (!visible(n.lo, n.hi, lo, hi)) continue;
    if (n.count == 0) {
      stack_.push_back(n.next);
      stack_.push_back(ni + 1);
      continue;
    }
    for (std::uint32_t k = n.next; k < n.next + n.count; ++k) {
      const Eigen::AlignedBox3f& b = scene_.prim_bounds_[k];
      const float lo_w[3] = {b.min().x(), b.min().y(), b.min().z()};
      const float hi_w[3] = {b.max().x(), b.max().y(), b.max().z()};
      if (visible(lo_w, hi_w, lo, hi)) {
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
          for (int i = 0; i < 4; ++i) {
            float ti;
            hl[i] = ((mask >> i) & 1) &&
                            scene_.hitPrimitive(k, origin_, packet.direction(4 * g + i),
                                                Eigen::Vector3f(inv[0][i], inv[1][i], inv[2][i]),
                                                local_origin_[k], tl[i], ti)
                        ? -1
                        : 0;
            if (hl[i]) tl[i] = ti;
          }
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

}  // namespace

// castPacket's SSE2 walk with the eight rays of a packet in one register: the same tests per
// lane, the same passes; cones one ray at a time and terrain tiles four at a time, as there.
// kPackets consecutive packets share their first walk (a lane's result does not depend on the
// other lanes of its walk); a packet after the first keeps its part of it if the hint it starts
// from is the walk's, else it walks again.
template <int kPackets>
__attribute__((target("avx"))) void CoherentRayCaster::castPacketsWide(Packet* const* packets,
                                                                       std::uint32_t& hint) const {
  constexpr int kRays = Packet::kRays;
  static_assert(kRays == 8);
  const std::size_t n = scene_.prims_.size();
  const __m256 zero = _mm256_setzero_ps();
  detail::Rays8 rays[kPackets];
  __m256 limit[kPackets];
  __m256 start[kPackets];
  for (int g = 0; g < kPackets; ++g) {
    const Packet& packet = *packets[g];
    for (int a = 0; a < 3; ++a) {
      // Two 16-byte loads: the renderer writes the directions four at a time, and one 32-byte
      // load of two such stores would wait for both to reach the cache (no store forwarding).
      rays[g].d[a] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(packet.dir[a])),
                                          _mm_load_ps(packet.dir[a] + 4), 1);
      rays[g].inv[a] = detail::safeInverse8(rays[g].d[a]);
    }
    // packetStart in lanes: the same nextUp and the same plane distances (the divisions of the
    // lanes that do not look down are ignored, as the scalar code skips them).
    limit[g] = _mm256_insertf128_ps(
        _mm256_castps128_ps256(detail::nextUp4(_mm_load_ps(packet.max_range))),
        detail::nextUp4(_mm_load_ps(packet.max_range + 4)), 1);
    start[g] = limit[g];
    const __m256 down = _mm256_cmp_ps(rays[g].d[2], zero, _CMP_LT_OQ);
    for (float hp : scene_.planes_) {
      const __m256 t = _mm256_div_ps(_mm256_set1_ps(hp - origin_.z()), rays[g].d[2]);
      start[g] = detail::select8(_mm256_and_ps(down, _mm256_cmp_ps(t, start[g], _CMP_LT_OQ)), t,
                                 start[g]);
    }
    if (below_terrain_) {
      alignas(32) float s[kRays];
      _mm256_store_ps(s, start[g]);
      for (int i = 0; i < kRays; ++i)
        s[i] = scene_.terrainUnderside(origin_, packet.direction(i), s[i]);
      start[g] = _mm256_load_ps(s);
    }
  }
  alignas(32) float best[kPackets][kRays];
  alignas(32) std::uint32_t index[kPackets][kRays];
  int any[kPackets];
  int other[kPackets];  // rays that hit a primitive other than the walk's hint
  // One walk with hint h for packets g0 .. g1 - 1.
  auto pass = [&](const std::uint32_t h, const int g0, const int g1)
                  __attribute__((target("avx"), always_inline)) {
    __m256 t_best[kPackets];
    __m256 hit_any[kPackets];
    __m256 hit_other[kPackets];
    __m256 hit_index[kPackets];  // the primitive's index bits
    for (int g = g0; g < g1; ++g) {
      t_best[g] = start[g];
      hit_any[g] = zero;
      hit_other[g] = zero;
      hit_index[g] = zero;
    }
    auto test = [&](std::uint32_t k, const __m256(&active)[kPackets])
                    __attribute__((target("avx"), always_inline)) {
      const Primitive& p = scene_.prims_[k];
      const __m256 k_index = _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(k)));
      for (int g = g0; g < g1; ++g) {
        if (kPackets > 1 && _mm256_movemask_ps(active[g]) == 0) continue;
        __m256 t;
        __m256 hit;
        if (detail::hasLaneForm(p.kind)) {
          hit = _mm256_and_ps(active[g],
                              detail::hitCanonical8(p, local_origin_[k], rays[g], t_best[g], t));
        } else if (p.kind == PrimitiveKind::kTerrainTile) {
          const auto field = static_cast<std::size_t>(p.field);
          __m128 t_h[2], hit_h[2];
          for (int q = 0; q < 2; ++q) {
            const __m128 active_h = half(active[g], q);
            t_h[q] = _mm_setzero_ps();
            hit_h[q] = _mm_setzero_ps();
            if (_mm_movemask_ps(active_h) == 0) continue;
            detail::Rays4 rays_h;
            for (int a = 0; a < 3; ++a) {
              rays_h.d[a] = half(rays[g].d[a], q);
              rays_h.inv[a] = half(rays[g].inv[a], q);
            }
            hit_h[q] = detail::hitTerrainTile4(scene_.fields_[field],
                                               scene_.field_inv_cell_[field], p, origin_, rays_h,
                                               half(t_best[g], q), active_h, t_h[q]);
          }
          t = _mm256_insertf128_ps(_mm256_castps128_ps256(t_h[0]), t_h[1], 1);
          hit = _mm256_insertf128_ps(_mm256_castps128_ps256(hit_h[0]), hit_h[1], 1);
        } else {
          const int mask = _mm256_movemask_ps(active[g]);
          alignas(32) float tl[kRays];
          alignas(32) std::int32_t hl[kRays];
          alignas(32) float inv[3][kRays];
          _mm256_store_ps(tl, t_best[g]);
          for (int a = 0; a < 3; ++a)
            _mm256_store_ps(inv[a], rays[g].inv[a]);
          for (int i = 0; i < kRays; ++i) {
            float ti;
            hl[i] = ((mask >> i) & 1) &&
                            scene_.hitPrimitive(k, origin_, packets[g]->direction(i),
                                                Eigen::Vector3f(inv[0][i], inv[1][i], inv[2][i]),
                                                local_origin_[k], tl[i], ti)
                        ? -1
                        : 0;
            if (hl[i]) tl[i] = ti;
          }
          t = _mm256_load_ps(tl);
          hit = _mm256_castsi256_ps(_mm256_load_si256(reinterpret_cast<const __m256i*>(hl)));
        }
        t_best[g] = detail::select8(hit, t, t_best[g]);
        hit_index[g] = detail::select8(hit, k_index, hit_index[g]);
        hit_any[g] = _mm256_or_ps(hit_any[g], hit);
        if (k != h) hit_other[g] = _mm256_or_ps(hit_other[g], hit);
      }
    };
    __m256 active[kPackets];
    if (h < n) {
      for (int g = g0; g < g1; ++g)
        active[g] = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
      test(h, active);
    }
    for (const Candidate& c : candidates_) {
      const __m256 dist = _mm256_set1_ps(c.dist);
      int live = 0;
      for (int g = g0; g < g1; ++g) {
        active[g] = _mm256_cmp_ps(dist, t_best[g], _CMP_LT_OQ);
        live |= _mm256_movemask_ps(active[g]);
      }
      if (live == 0) break;
      if (c.index == h) continue;
      const __m256 lo_a[3] = {_mm256_set1_ps(c.lo[0]), _mm256_set1_ps(c.lo[1]),
                              _mm256_set1_ps(c.lo[2])};
      const __m256 hi_a[3] = {_mm256_set1_ps(c.hi[0]), _mm256_set1_ps(c.hi[1]),
                              _mm256_set1_ps(c.hi[2])};
      live = 0;
      for (int g = g0; g < g1; ++g) {
        __m256 t0 = zero;
        __m256 t1 = t_best[g];
        for (int a = 0; a < 3; ++a) {
          const __m256 lo = _mm256_mul_ps(lo_a[a], rays[g].inv[a]);
          const __m256 hi = _mm256_mul_ps(hi_a[a], rays[g].inv[a]);
          t0 = _mm256_max_ps(_mm256_min_ps(hi, lo), t0);
          t1 = _mm256_min_ps(_mm256_max_ps(lo, hi), t1);
        }
        active[g] = _mm256_andnot_ps(_mm256_cmp_ps(t0, t1, _CMP_GT_OQ), active[g]);
        live |= _mm256_movemask_ps(active[g]);
      }
      if (live == 0) continue;
      test(c.index, active);
    }
    for (int g = g0; g < g1; ++g) {
      _mm256_store_ps(best[g], t_best[g]);
      _mm256_store_ps(reinterpret_cast<float*>(index[g]), hit_index[g]);
      any[g] = _mm256_movemask_ps(hit_any[g]);
      other[g] = _mm256_movemask_ps(hit_other[g]);
    }
  };
  const std::uint32_t walk_hint = hint;
  pass(walk_hint, 0, kPackets);
  for (int g = 0; g < kPackets; ++g) {
    Packet& packet = *packets[g];
    std::uint32_t pass_hint = hint;
    if (hint != walk_hint) pass(pass_hint, g, g + 1);
    if (other[g] == 0) {
      // Every ray that hit a primitive hit the hint: every ray's own hint is the pass's, so the
      // one pass gives every result and the hint stays.
      const __m256 t_best = _mm256_load_ps(best[g]);
      const __m256 in_range = _mm256_cmp_ps(t_best, limit[g], _CMP_LT_OQ);
      const int hits = _mm256_movemask_ps(in_range);
      _mm256_store_ps(packet.t, t_best);
      for (int i = 0; i < kRays; ++i)
        packet.hit[i] = (hits >> i) & 1;
      const __m256 prim =
          _mm256_and_ps(in_range, _mm256_load_ps(reinterpret_cast<float*>(index[g])));
      const __m256 none = _mm256_andnot_ps(
          in_range, _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(kNoPrimitive))));
      // A hit in range without a primitive (a ground plane, a terrain underside): kNoPrimitive.
      const int prim_lanes = hits & any[g];
      __m256 out = _mm256_or_ps(prim, none);
      if (prim_lanes != hits) {
        alignas(32) std::uint32_t p[kRays];
        _mm256_store_ps(reinterpret_cast<float*>(p), out);
        for (int i = 0; i < kRays; ++i) {
          if (((hits >> i) & 1) && !((any[g] >> i) & 1)) p[i] = kNoPrimitive;
        }
        out = _mm256_load_ps(reinterpret_cast<const float*>(p));
      }
      _mm256_store_ps(reinterpret_cast<float*>(packet.primitive), out);
      continue;
    }
    // The passes of castPacket.
    alignas(32) float limit_l[kRays];
    _mm256_store_ps(limit_l, limit[g]);
    std::uint32_t own_hint = pass_hint;
    for (int i = 0; i < kRays; ++i) {
      if (own_hint != pass_hint) {
        if (kRays - i > 2) {
          pass_hint = own_hint;
          pass(pass_hint, g, g + 1);
        } else {
          packet.hit[i] = castInto(packet.direction(i), packet.max_range[i], own_hint,
                                   &packet.primitive[i], packet.t[i]);
          continue;
        }
      }
      const bool hit_prim = (any[g] >> i) & 1;
      packet.t[i] = best[g][i];
      packet.hit[i] = best[g][i] < limit_l[i];
      packet.primitive[i] = hit_prim && best[g][i] < limit_l[i] ? index[g][i] : kNoPrimitive;
      if (hit_prim) own_hint = index[g][i];
    }
    hint = own_hint;
  }
}

__attribute__((target("avx"))) void CoherentRayCaster::castPacketWide(Packet& packet,
                                                                      std::uint32_t& hint) const {
  Packet* const packets[1] = {&packet};
  castPacketsWide<1>(packets, hint);
}

__attribute__((target("avx"))) void CoherentRayCaster::castPackets(Packet& first, Packet& second,
                                                                   std::uint32_t& hint) const {
  if (!wide_ || inside_plane_) {
    castPacket(first, hint);
    castPacket(second, hint);
    return;
  }
  Packet* const packets[2] = {&first, &second};
  castPacketsWide<2>(packets, hint);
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
