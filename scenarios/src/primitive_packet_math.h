#pragma once
// Four rays against one canonical primitive in SSE2 lanes (x86-64 baseline): Scene::hitPrimitive
// for boxes, ellipsoids and cylinders with, in every lane, the IEEE operations of
// primitive_math.h in the same order (branches become lane masks), so a lane's result is the
// scalar call's float for that ray. Eigen's three-term sums (dot, squaredNorm, a 3x3 matrix times
// a vector) add as x0 + (x1 + x2); the lanes do the same. Cones have no lane form: the caller
// casts them one ray at a time; terrain tiles have theirs in terrain_packet_math.h.
// With GLEANMER_PACKET_AVX the same tests also exist for eight rays in one AVX register
// (hitCanonical8: the functions of the four-lane form, operation for operation, in 256-bit
// form; no FMA), compiled per function for AVX and picked at run time by the caller.

#if defined(__SSE2__)
#include <emmintrin.h>

#include "primitive_math.h"

namespace gleanmer::scenarios::detail {

// Four world rays (unit directions and their safeInverse), one per lane.
struct Rays4 {
  __m128 d[3];
  __m128 inv[3];
};

inline __m128 select4(__m128 mask, __m128 a, __m128 b) {
  return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}

inline __m128 negate4(__m128 x) {
  return _mm_xor_ps(x, _mm_set1_ps(-0.0f));
}

// x0 + (x1 + x2), Eigen's order for a sum of three products.
inline __m128 sum3(__m128 x0, __m128 x1, __m128 x2) {
  return _mm_add_ps(x0, _mm_add_ps(x1, x2));
}

// safeInverse per lane: 1 / copysign(max(|c|, 1e-30), c).
inline __m128 safeInverse4(__m128 c) {
  const __m128 sign = _mm_set1_ps(-0.0f);
  const __m128 mag = _mm_andnot_ps(sign, c);
  // std::max(|c|, 1e-30f) = |c| < 1e-30 ? 1e-30 : |c|, i.e. maxps(1e-30, |c|) with |c| second.
  const __m128 clamped = _mm_max_ps(_mm_set1_ps(1e-30f), mag);
  return _mm_div_ps(_mm_set1_ps(1.0f), _mm_or_ps(clamped, _mm_and_ps(sign, c)));
}

// nextUp per lane (the integer steps in SSE2).
inline __m128 nextUp4(__m128 x) {
  const __m128 zero = _mm_setzero_ps();
  const __m128i bits = _mm_castps_si128(x);
  const __m128i one = _mm_set1_epi32(1);
  const __m128 step = select4(_mm_cmpgt_ps(x, zero), _mm_castsi128_ps(_mm_add_epi32(bits, one)),
                              _mm_castsi128_ps(_mm_sub_epi32(bits, one)));
  const __m128 up = select4(_mm_cmpeq_ps(x, zero),
                            _mm_set1_ps(std::numeric_limits<float>::denorm_min()), step);
  return select4(_mm_cmplt_ps(x, _mm_set1_ps(kInf)), up, x);  // !(x < inf): x
}

// slab() per lane for a uniform origin coordinate and bounds: t0/t1 narrowed as std::max /
// std::min do (maxps(x, y) = x > y ? x : y, so std::max(t0, a) = (t0 < a) ? a : t0 is
// maxps(a, t0)). The emptiness test is left to the caller: t0 and t1 only move towards each
// other, so the last slab's t0 <= t1 implies the earlier ones.
inline void slab4(float o, __m128 inv, float lo, float hi, __m128& t0, __m128& t1) {
  __m128 a = _mm_mul_ps(_mm_set1_ps(lo - o), inv);
  __m128 b = _mm_mul_ps(_mm_set1_ps(hi - o), inv);
  const __m128 lo_t = _mm_min_ps(b, a);  // a > b ? b : a
  const __m128 hi_t = _mm_max_ps(a, b);  // a > b ? a : b
  t0 = _mm_max_ps(lo_t, t0);
  t1 = _mm_min_ps(hi_t, t1);
}

// quadraticRoots per lane (uniform or per-lane c); returns the lanes that have roots.
inline __m128 quadraticRoots4(__m128 a, __m128 b, __m128 c, __m128& r0, __m128& r1) {
  const __m128 zero = _mm_setzero_ps();
  const __m128 disc = _mm_sub_ps(_mm_mul_ps(b, b), _mm_mul_ps(a, c));
  const __m128 roots = _mm_cmpnlt_ps(disc, zero);  // !(disc < 0)
  const __m128 s = _mm_sqrt_ps(disc);
  const __m128 q =
      select4(_mm_cmpge_ps(b, zero), negate4(_mm_add_ps(b, s)), negate4(_mm_sub_ps(b, s)));
  const __m128 q_zero = _mm_cmpeq_ps(q, zero);
  const __m128 x0 = _mm_div_ps(q, a);
  const __m128 x1 = _mm_div_ps(c, q);
  const __m128 lo = _mm_min_ps(x1, x0);  // x0 > x1 ? x1 : x0
  const __m128 hi = _mm_max_ps(x0, x1);
  r0 = _mm_andnot_ps(q_zero, lo);  // q == 0: both roots 0
  r1 = _mm_andnot_ps(q_zero, hi);
  return roots;
}

// Scene::hitPrimitive for a box, ellipsoid or cylinder `p` (not a cone, not a terrain tile):
// returns the lanes that hit with t < t_max and puts their distance in `t`. `o` is the
// primitive's local origin (p.localPoint of the rays' common origin).
[[gnu::always_inline]] inline __m128 hitCanonical4(const Primitive& p, const Eigen::Vector3f& o,
                                                   const Rays4& rays, __m128 t_max, __m128& t) {
  const __m128 zero = _mm_setzero_ps();
  __m128 d[3], inv[3];
  if (p.axis_aligned) {
    for (int a = 0; a < 3; ++a) {
      d[a] = rays.d[a];
      inv[a] = rays.inv[a];
    }
  } else {
    // localDir: rotation^T d, row a of rotation^T being column a of rotation.
    const Eigen::Matrix3f& r = p.rotation;
    for (int a = 0; a < 3; ++a) {
      d[a] = sum3(_mm_mul_ps(_mm_set1_ps(r(0, a)), rays.d[0]),
                  _mm_mul_ps(_mm_set1_ps(r(1, a)), rays.d[1]),
                  _mm_mul_ps(_mm_set1_ps(r(2, a)), rays.d[2]));
      inv[a] = safeInverse4(d[a]);
    }
  }
  const Eigen::Vector3f& size = p.size;
  __m128 t0 = _mm_set1_ps(-kInf);
  __m128 t1 = _mm_set1_ps(kInf);
  __m128 hit;
  switch (p.kind) {
    case PrimitiveKind::kBox:
      slab4(o.x(), inv[0], -size.x(), size.x(), t0, t1);
      slab4(o.y(), inv[1], -size.y(), size.y(), t0, t1);
      slab4(o.z(), inv[2], -size.z(), size.z(), t0, t1);
      hit = _mm_cmple_ps(t0, t1);
      break;
    case PrimitiveKind::kEllipsoid: {
      const Eigen::Vector3f os = o.cwiseQuotient(size);
      __m128 ds[3];
      for (int a = 0; a < 3; ++a)
        ds[a] = _mm_div_ps(d[a], _mm_set1_ps(size[a]));
      const __m128 qa =
          sum3(_mm_mul_ps(ds[0], ds[0]), _mm_mul_ps(ds[1], ds[1]), _mm_mul_ps(ds[2], ds[2]));
      const __m128 qb =
          sum3(_mm_mul_ps(_mm_set1_ps(os.x()), ds[0]), _mm_mul_ps(_mm_set1_ps(os.y()), ds[1]),
               _mm_mul_ps(_mm_set1_ps(os.z()), ds[2]));
      const __m128 qc = _mm_set1_ps(os.squaredNorm() - 1.0f);
      hit = _mm_and_ps(_mm_cmpgt_ps(qa, zero), quadraticRoots4(qa, qb, qc, t0, t1));
      break;
    }
    case PrimitiveKind::kCylinder: {
      slab4(o.z(), inv[2], -size.z(), size.z(), t0, t1);
      hit = _mm_cmple_ps(t0, t1);
      const float r2 = size.x() * size.x();
      const __m128 qa = _mm_add_ps(_mm_mul_ps(d[0], d[0]), _mm_mul_ps(d[1], d[1]));
      const __m128 qb =
          _mm_add_ps(_mm_mul_ps(_mm_set1_ps(o.x()), d[0]), _mm_mul_ps(_mm_set1_ps(o.y()), d[1]));
      const float c = o.x() * o.x() + o.y() * o.y() - r2;
      const __m128 parallel = _mm_cmplt_ps(qa, _mm_set1_ps(kTiny));
      // Parallel to the axis: inside the radius or not, the same for every lane.
      const __m128 parallel_ok = c > 0.0f ? zero : parallel;
      __m128 r0, r1;
      const __m128 roots = quadraticRoots4(qa, qb, _mm_set1_ps(c), r0, r1);
      const __m128 q0 = _mm_max_ps(r0, t0);  // std::max(t0, r0)
      const __m128 q1 = _mm_min_ps(r1, t1);  // std::min(t1, r1)
      const __m128 round_ok = _mm_andnot_ps(parallel, _mm_and_ps(roots, _mm_cmple_ps(q0, q1)));
      t0 = select4(parallel, t0, q0);
      t1 = select4(parallel, t1, q1);
      hit = _mm_and_ps(hit, _mm_or_ps(parallel_ok, round_ok));
      break;
    }
    default:
      t = zero;
      return zero;  // not reached: the caller casts other kinds one ray at a time
  }
  // !hit || t_out < 0: no hit; th = std::max(t_in, 0) = (t_in < 0) ? 0 : t_in; th < t_max.
  const __m128 th = _mm_max_ps(zero, t0);
  t = th;
  return _mm_and_ps(_mm_and_ps(hit, _mm_cmpnlt_ps(t1, zero)), _mm_cmplt_ps(th, t_max));
}

// Whether the lane form covers primitives of this kind.
inline bool hasLaneForm(PrimitiveKind kind) {
  return kind == PrimitiveKind::kBox || kind == PrimitiveKind::kEllipsoid ||
         kind == PrimitiveKind::kCylinder;
}

}  // namespace gleanmer::scenarios::detail
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define GLEANMER_PACKET_AVX 1  // the compiler can target AVX per function and test for it
#define GLEANMER_AVX_INLINE __attribute__((target("avx"), always_inline)) inline

namespace gleanmer::scenarios::detail {

// Eight world rays (unit directions and their safeInverse), one per lane.
struct Rays8 {
  __m256 d[3];
  __m256 inv[3];
};

// Bitwise, as select4 (GCC lowers blendv to per-lane branches without AVX2's integer compares).
GLEANMER_AVX_INLINE __m256 select8(__m256 mask, __m256 a, __m256 b) {
  return _mm256_or_ps(_mm256_and_ps(mask, a), _mm256_andnot_ps(mask, b));
}

GLEANMER_AVX_INLINE __m256 negate8(__m256 x) {
  return _mm256_xor_ps(x, _mm256_set1_ps(-0.0f));
}

GLEANMER_AVX_INLINE __m256 sum3(__m256 x0, __m256 x1, __m256 x2) {
  return _mm256_add_ps(x0, _mm256_add_ps(x1, x2));
}

GLEANMER_AVX_INLINE __m256 safeInverse8(__m256 c) {
  const __m256 sign = _mm256_set1_ps(-0.0f);
  const __m256 mag = _mm256_andnot_ps(sign, c);
  const __m256 clamped = _mm256_max_ps(_mm256_set1_ps(1e-30f), mag);
  return _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_or_ps(clamped, _mm256_and_ps(sign, c)));
}

GLEANMER_AVX_INLINE void slab8(float o, __m256 inv, float lo, float hi, __m256& t0, __m256& t1) {
  const __m256 a = _mm256_mul_ps(_mm256_set1_ps(lo - o), inv);
  const __m256 b = _mm256_mul_ps(_mm256_set1_ps(hi - o), inv);
  const __m256 lo_t = _mm256_min_ps(b, a);
  const __m256 hi_t = _mm256_max_ps(a, b);
  t0 = _mm256_max_ps(lo_t, t0);
  t1 = _mm256_min_ps(hi_t, t1);
}

// SSE's compares, ordered where SSE's are (lt, le, eq, ge, gt) and unordered for nlt.
GLEANMER_AVX_INLINE __m256 quadraticRoots8(__m256 a, __m256 b, __m256 c, __m256& r0,
                                           __m256& r1) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 disc = _mm256_sub_ps(_mm256_mul_ps(b, b), _mm256_mul_ps(a, c));
  const __m256 roots = _mm256_cmp_ps(disc, zero, _CMP_NLT_UQ);
  const __m256 s = _mm256_sqrt_ps(disc);
  const __m256 q = select8(_mm256_cmp_ps(b, zero, _CMP_GE_OQ), negate8(_mm256_add_ps(b, s)),
                           negate8(_mm256_sub_ps(b, s)));
  const __m256 q_zero = _mm256_cmp_ps(q, zero, _CMP_EQ_OQ);
  const __m256 x0 = _mm256_div_ps(q, a);
  const __m256 x1 = _mm256_div_ps(c, q);
  const __m256 lo = _mm256_min_ps(x1, x0);
  const __m256 hi = _mm256_max_ps(x0, x1);
  r0 = _mm256_andnot_ps(q_zero, lo);
  r1 = _mm256_andnot_ps(q_zero, hi);
  return roots;
}

// hitCanonical4 for eight rays.
GLEANMER_AVX_INLINE __m256 hitCanonical8(const Primitive& p, const Eigen::Vector3f& o,
                                         const Rays8& rays, __m256 t_max, __m256& t) {
  const __m256 zero = _mm256_setzero_ps();
  __m256 d[3], inv[3];
  if (p.axis_aligned) {
    for (int a = 0; a < 3; ++a) {
      d[a] = rays.d[a];
      inv[a] = rays.inv[a];
    }
  } else {
    const Eigen::Matrix3f& r = p.rotation;
    for (int a = 0; a < 3; ++a) {
      d[a] = sum3(_mm256_mul_ps(_mm256_set1_ps(r(0, a)), rays.d[0]),
                  _mm256_mul_ps(_mm256_set1_ps(r(1, a)), rays.d[1]),
                  _mm256_mul_ps(_mm256_set1_ps(r(2, a)), rays.d[2]));
      inv[a] = safeInverse8(d[a]);
    }
  }
  const Eigen::Vector3f& size = p.size;
  __m256 t0 = _mm256_set1_ps(-kInf);
  __m256 t1 = _mm256_set1_ps(kInf);
  __m256 hit;
  switch (p.kind) {
    case PrimitiveKind::kBox:
      slab8(o.x(), inv[0], -size.x(), size.x(), t0, t1);
      slab8(o.y(), inv[1], -size.y(), size.y(), t0, t1);
      slab8(o.z(), inv[2], -size.z(), size.z(), t0, t1);
      hit = _mm256_cmp_ps(t0, t1, _CMP_LE_OQ);
      break;
    case PrimitiveKind::kEllipsoid: {
      const Eigen::Vector3f os = o.cwiseQuotient(size);
      __m256 ds[3];
      for (int a = 0; a < 3; ++a)
        ds[a] = _mm256_div_ps(d[a], _mm256_set1_ps(size[a]));
      const __m256 qa = sum3(_mm256_mul_ps(ds[0], ds[0]), _mm256_mul_ps(ds[1], ds[1]),
                             _mm256_mul_ps(ds[2], ds[2]));
      const __m256 qb = sum3(_mm256_mul_ps(_mm256_set1_ps(os.x()), ds[0]),
                             _mm256_mul_ps(_mm256_set1_ps(os.y()), ds[1]),
                             _mm256_mul_ps(_mm256_set1_ps(os.z()), ds[2]));
      const __m256 qc = _mm256_set1_ps(os.squaredNorm() - 1.0f);
      hit = _mm256_and_ps(_mm256_cmp_ps(qa, zero, _CMP_GT_OQ), quadraticRoots8(qa, qb, qc, t0, t1));
      break;
    }
    case PrimitiveKind::kCylinder: {
      slab8(o.z(), inv[2], -size.z(), size.z(), t0, t1);
      hit = _mm256_cmp_ps(t0, t1, _CMP_LE_OQ);
      const float r2 = size.x() * size.x();
      const __m256 qa = _mm256_add_ps(_mm256_mul_ps(d[0], d[0]), _mm256_mul_ps(d[1], d[1]));
      const __m256 qb = _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(o.x()), d[0]),
                                      _mm256_mul_ps(_mm256_set1_ps(o.y()), d[1]));
      const float c = o.x() * o.x() + o.y() * o.y() - r2;
      const __m256 parallel = _mm256_cmp_ps(qa, _mm256_set1_ps(kTiny), _CMP_LT_OQ);
      const __m256 parallel_ok = c > 0.0f ? zero : parallel;
      __m256 r0, r1;
      const __m256 roots = quadraticRoots8(qa, qb, _mm256_set1_ps(c), r0, r1);
      const __m256 q0 = _mm256_max_ps(r0, t0);
      const __m256 q1 = _mm256_min_ps(r1, t1);
      const __m256 round_ok = _mm256_andnot_ps(
          parallel, _mm256_and_ps(roots, _mm256_cmp_ps(q0, q1, _CMP_LE_OQ)));
      t0 = select8(parallel, t0, q0);
      t1 = select8(parallel, t1, q1);
      hit = _mm256_and_ps(hit, _mm256_or_ps(parallel_ok, round_ok));
      break;
    }
    default:
      t = zero;
      return zero;  // not reached: the caller casts other kinds four or one ray at a time
  }
  const __m256 th = _mm256_max_ps(zero, t0);
  t = th;
  return _mm256_and_ps(_mm256_and_ps(hit, _mm256_cmp_ps(t1, zero, _CMP_NLT_UQ)),
                       _mm256_cmp_ps(th, t_max, _CMP_LT_OQ));
}

}  // namespace gleanmer::scenarios::detail
#endif
#endif
