#pragma once
// Four rays against one terrain tile in SSE2 lanes: Scene::hitTerrainTile with, in every lane,
// its IEEE operations in the same order (branches become lane masks, the cell walk goes on while
// any lane walks), so a lane's result is the scalar call's float for that ray. std::min and
// std::max keep their operand order (minps/maxps differ from them for equal zeros of either
// sign), and the heights are read one lane at a time.

#if defined(__SSE2__)
#include <emmintrin.h>

#include <cstdint>
#include <limits>

#include "gleanmer/scenarios/height_field.h"
#include "gleanmer/scenarios/primitive.h"
#include "primitive_packet_math.h"
#include "terrain_tile.h"

namespace gleanmer::scenarios::detail {

// std::min(a, b) = (b < a) ? b : a and std::max(a, b) = (a < b) ? b : a, per lane.
inline __m128 stdMin4(__m128 a, __m128 b) {
  return select4(_mm_cmplt_ps(b, a), b, a);
}
inline __m128 stdMax4(__m128 a, __m128 b) {
  return select4(_mm_cmplt_ps(a, b), b, a);
}
inline __m128i selectInt4(__m128i mask, __m128i a, __m128i b) {
  return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b));
}
// std::clamp(v, lo, hi) of 32-bit integers (SSE2 has no integer min / max).
inline __m128i clampInt4(__m128i v, int lo, int hi) {
  const __m128i l = _mm_set1_epi32(lo);
  const __m128i h = _mm_set1_epi32(hi);
  return selectInt4(_mm_cmplt_epi32(v, l), l, selectInt4(_mm_cmpgt_epi32(v, h), h, v));
}

// Lanes in `active` that hit the tile before `t_max`: the mask, their distances in `t_hit`
// (Scene::hitPrimitive's test for a tile: hitTerrainTile and t < t_max). `inv_cell` is 1 / cell.
inline __m128 hitTerrainTile4(const HeightField& f, float inv_cell, const Primitive& tile,
                              const Eigen::Vector3f& o, const Rays4& r, __m128 t_max, __m128 active,
                              __m128& t_hit) {
  const __m128 zero = _mm_setzero_ps();
  const __m128 sign = _mm_set1_ps(-0.0f);
  const auto [i_lo, j_lo, i_hi, j_hi, x0, y0, x1, y1] = detail::tileRect(f, tile);

  // Clip the ray to the tile's xy rectangle and to z >= bottom.
  __m128 t0 = zero;
  __m128 t1 = _mm_set1_ps(std::numeric_limits<float>::infinity());
  slab4(o.x(), r.inv[0], x0, x1, t0, t1);
  slab4(o.y(), r.inv[1], y0, y1, t0, t1);
  // ... and to the slab between the bottom and the tile's highest vertex.
  const float top = tile.size.z();
  const __m128 down = _mm_cmplt_ps(r.d[2], zero);
  const __m128 to_top = _mm_mul_ps(_mm_set1_ps(top - o.z()), r.inv[2]);
  const __m128 to_bottom = _mm_mul_ps(_mm_set1_ps(f.bottom - o.z()), r.inv[2]);
  __m128 live = active;
  if (o.z() > top) live = _mm_and_ps(live, down);
  const __m128 t0_up = o.z() < f.bottom ? stdMax4(t0, to_bottom) : t0;
  t0 = select4(down, stdMax4(t0, to_top), t0_up);
  t1 = select4(down, stdMin4(t1, to_bottom), stdMin4(t1, to_top));
  live = _mm_andnot_ps(_mm_or_ps(_mm_cmpgt_ps(t0, t1), _mm_cmpge_ps(t0, t_max)), live);
  // !(t0 < t_max) is t0 >= t_max for non-NaN t0, which t0 always is.
  __m128 hit = zero;
  t_hit = zero;
  if (_mm_movemask_ps(live) == 0) return hit;

  // 2D DDA over the cells the ray crosses between t0 and t1.
  const __m128 ox_w = _mm_set1_ps(o.x());
  const __m128 oy_w = _mm_set1_ps(o.y());
  const __m128 oz_w = _mm_set1_ps(o.z());
  const __m128 fox = _mm_set1_ps(f.origin.x());
  const __m128 foy = _mm_set1_ps(f.origin.y());
  const __m128 cell = _mm_set1_ps(f.cell);
  const __m128 inv_c = _mm_set1_ps(inv_cell);
  __m128i i = clampInt4(_mm_cvttps_epi32(_mm_mul_ps(
                            _mm_sub_ps(_mm_add_ps(ox_w, _mm_mul_ps(t0, r.d[0])), fox), inv_c)),
                        i_lo, i_hi);
  __m128i j = clampInt4(_mm_cvttps_epi32(_mm_mul_ps(
                            _mm_sub_ps(_mm_add_ps(oy_w, _mm_mul_ps(t0, r.d[1])), foy), inv_c)),
                        j_lo, j_hi);
  const __m128i one_i = _mm_set1_epi32(1);
  const __m128i forward_i = _mm_castps_si128(_mm_cmpgt_ps(r.inv[0], zero));
  const __m128i forward_j = _mm_castps_si128(_mm_cmpgt_ps(r.inv[1], zero));
  const __m128i step_i = selectInt4(forward_i, one_i, _mm_set1_epi32(-1));
  const __m128i step_j = selectInt4(forward_j, one_i, _mm_set1_epi32(-1));
  auto boundary = [&](__m128 origin, __m128i c, __m128i forward, __m128 o_axis, __m128 inv) {
    const __m128 fc = _mm_cvtepi32_ps(selectInt4(forward, _mm_add_epi32(c, one_i), c));
    return _mm_mul_ps(_mm_sub_ps(_mm_add_ps(origin, _mm_mul_ps(cell, fc)), o_axis), inv);
  };
  __m128 tx = boundary(fox, i, forward_i, ox_w, r.inv[0]);
  __m128 ty = boundary(foy, j, forward_j, oy_w, r.inv[1]);
  const __m128 dtx = _mm_mul_ps(cell, _mm_andnot_ps(sign, r.inv[0]));
  const __m128 dty = _mm_mul_ps(cell, _mm_andnot_ps(sign, r.inv[1]));
  const __m128 ddiag = _mm_sub_ps(r.d[0], r.d[1]);
  const __m128 crosses = _mm_cmpgt_ps(_mm_andnot_ps(sign, ddiag), _mm_set1_ps(1e-12f));
  const __m128 inv_ddiag = _mm_and_ps(crosses, _mm_div_ps(_mm_set1_ps(1.0f), ddiag));
  const __m128 dx = _mm_mul_ps(r.d[0], inv_c);
  const __m128 dy = _mm_mul_ps(r.d[1], inv_c);
  const __m128 half = _mm_set1_ps(0.5f);

  __m128 ta = t0;
  for (;;) {
    const __m128 tb = stdMin4(stdMin4(tx, ty), t1);
    const __m128 cx = _mm_add_ps(fox, _mm_mul_ps(cell, _mm_cvtepi32_ps(i)));
    const __m128 cy = _mm_add_ps(foy, _mm_mul_ps(cell, _mm_cvtepi32_ps(j)));
    const __m128 ox = _mm_mul_ps(_mm_sub_ps(ox_w, cx), inv_c);
    const __m128 oy = _mm_mul_ps(_mm_sub_ps(oy_w, cy), inv_c);
    const __m128 tm = _mm_mul_ps(_mm_sub_ps(_mm_sub_ps(cx, ox_w), _mm_sub_ps(cy, oy_w)), inv_ddiag);
    const __m128 split =
        _mm_and_ps(crosses, _mm_and_ps(_mm_cmpgt_ps(tm, ta), _mm_cmplt_ps(tm, tb)));
    // The cell's heights, one lane at a time (lanes no longer walking read cell (i_lo, j_lo)).
    alignas(16) std::int32_t ci[4], cj[4];
    alignas(16) float h00_l[4], h10_l[4], h01_l[4], h11_l[4];
    const __m128i live_i = _mm_castps_si128(live);
    _mm_store_si128(reinterpret_cast<__m128i*>(ci), selectInt4(live_i, i, _mm_set1_epi32(i_lo)));
    _mm_store_si128(reinterpret_cast<__m128i*>(cj), selectInt4(live_i, j, _mm_set1_epi32(j_lo)));
    for (int l = 0; l < 4; ++l) {
      h00_l[l] = f.vertex(ci[l], cj[l]);
      h10_l[l] = f.vertex(ci[l] + 1, cj[l]);
      h01_l[l] = f.vertex(ci[l], cj[l] + 1);
      h11_l[l] = f.vertex(ci[l] + 1, cj[l] + 1);
    }
    const __m128 h00 = _mm_load_ps(h00_l);
    const __m128 h10 = _mm_load_ps(h10_l);
    const __m128 h01 = _mm_load_ps(h01_l);
    const __m128 h11 = _mm_load_ps(h11_l);
    // One piece [pa, pb] of the ray in the cell, for the lanes in `lanes`.
    auto piece = [&](__m128 lanes, __m128 pa, __m128 pb) {
      const __m128 pm = _mm_mul_ps(half, _mm_add_ps(pa, pb));
      const __m128 lower =
          _mm_cmpge_ps(_mm_add_ps(ox, _mm_mul_ps(pm, dx)), _mm_add_ps(oy, _mm_mul_ps(pm, dy)));
      const __m128 a = select4(lower, _mm_sub_ps(h10, h00), _mm_sub_ps(h11, h01));
      const __m128 b = select4(lower, _mm_sub_ps(h11, h10), _mm_sub_ps(h01, h00));
      auto g = [&](__m128 t) {
        return _mm_sub_ps(
            _mm_add_ps(oz_w, _mm_mul_ps(t, r.d[2])),
            _mm_add_ps(_mm_add_ps(h00, _mm_mul_ps(a, _mm_add_ps(ox, _mm_mul_ps(t, dx)))),
                       _mm_mul_ps(b, _mm_add_ps(oy, _mm_mul_ps(t, dy)))));
      };
      const __m128 ga = g(pa);
      const __m128 gb = g(pb);
      const __m128 at_a = _mm_and_ps(lanes, _mm_cmple_ps(ga, zero));
      const __m128 at_b = _mm_andnot_ps(at_a, _mm_and_ps(lanes, _mm_cmple_ps(gb, zero)));
      const __m128 t_b =
          _mm_add_ps(pa, _mm_mul_ps(_mm_sub_ps(pb, pa), _mm_div_ps(ga, _mm_sub_ps(ga, gb))));
      t_hit = select4(at_a, pa, select4(at_b, t_b, t_hit));
      const __m128 found = _mm_or_ps(at_a, at_b);
      hit = _mm_or_ps(hit, found);
      live = _mm_andnot_ps(found, live);
    };
    piece(live, ta, select4(split, tm, tb));
    piece(_mm_and_ps(live, split), tm, tb);
    live = _mm_andnot_ps(_mm_or_ps(_mm_cmpge_ps(tb, t1), _mm_cmpge_ps(tb, t_max)), live);
    const __m128 along_x = _mm_cmple_ps(tx, ty);
    const __m128i along_x_i = _mm_castps_si128(along_x);
    i = selectInt4(along_x_i, _mm_add_epi32(i, step_i), i);
    tx = select4(along_x, _mm_add_ps(tx, dtx), tx);
    j = selectInt4(along_x_i, j, _mm_add_epi32(j, step_j));
    ty = select4(along_x, ty, _mm_add_ps(ty, dty));
    const __m128i out_i = _mm_or_si128(_mm_cmplt_epi32(i, _mm_set1_epi32(i_lo)),
                                       _mm_cmpgt_epi32(i, _mm_set1_epi32(i_hi)));
    const __m128i out_j = _mm_or_si128(_mm_cmplt_epi32(j, _mm_set1_epi32(j_lo)),
                                       _mm_cmpgt_epi32(j, _mm_set1_epi32(j_hi)));
    live = _mm_andnot_ps(_mm_castsi128_ps(selectInt4(along_x_i, out_i, out_j)), live);
    if (_mm_movemask_ps(live) == 0) break;
    ta = tb;
  }
  // hitPrimitive's t < t_max.
  return _mm_and_ps(hit, _mm_cmplt_ps(t_hit, t_max));
}

}  // namespace gleanmer::scenarios::detail
#endif
