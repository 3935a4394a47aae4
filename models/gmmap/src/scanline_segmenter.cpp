#include "gleanmer/gmmap/scanline_segmenter.h"

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace gleanmer::gmmap {

ScanlineSegmenter::ScanlineSegmenter(const CameraIntrinsics& k, const GmmapParams& p,
                                     const SlabTable& slabs)
    : p_(p),
      slabs_(&slabs),
      s_over_f_(p.adaptive_thresh_scale / (k.fx < k.fy ? k.fx : k.fy)),
      pixel_rays_(p.free_bases == FreeBasesMethod::kPixelRays),
      approximate_slope_(p.slope == SlopeMode::kApproximate) {
  const std::size_t slots = static_cast<std::size_t>(p.max_incomplete_clusters) + 1;
  slots_.resize(slots);
  hist_.resize(slots);
  order_.resize(slots);
  free_slots_.resize(slots);
  slot_instance_.resize(slots);
}

[[gnu::always_inline]] inline void ScanlineSegmenter::addPoint(const Lanes4& p, int u,
                                                               int depth_idx, SlotState& seg) {
  if (seg.n == 0 || depth_idx < seg.depth_idx) seg.depth_idx = depth_idx;
  seg.n += 1;
  if (seg.n == 1) {
    seg.left_point = p;
    seg.left_pixel = u;
  } else {
    seg.line_vec += p - seg.left_point;
    seg.slope = seg.line_vec[2] / seg.line_vec[0];
  }
  seg.right_pixel = u;
  seg.right_point = p;
  const Lanes4 d = seg.left_point - p;
  const Lanes4 dd = d * d;
  seg.plane_width = (dd[0] + dd[1]) + dd[2];  // dot(d, d)
}

namespace {

// Element-wise IEEE square root (sqrtps is correctly rounded per lane, like sqrtss).
inline Lanes4 sqrt4(Lanes4 v) {
#if defined(__SSE__)
  return _mm_sqrt_ps(v);
#else
  for (int k = 0; k < 4; ++k)
    v[k] = std::sqrt(v[k]);
  return v;
#endif
}

// The sums update of one point P = (x, y, z, l) (the SS datapath's accumulators) with its
// precomputed coefficients. The accumulators raw0, re0 and b0 are held here with their lanes
// rotated to (x, y, z, w) order (accumulateSums rotates them in and out of SegmentSums' (w, x,
// y, z) layout once per run), so P itself is the raw contribution and no per-point shuffle
// builds it. Every lane is the same IEEE product and sum as the scalar formula (see
// SegmentSums): a lane permutation of an element-wise accumulator does not change its values.
template <bool kPixelRays>
[[gnu::always_inline]] inline void addSums(const Lanes4& pv, const float* c, SegmentSums& sm) {
  const Lanes4 zero{};
  const Lanes4 q1 =
      __builtin_shuffle(pv, Mask4{0, 1, 1, 2}) * __builtin_shuffle(pv, Mask4{0, 0, 1, 0});
  const Lanes4 q2 = __builtin_shuffle(pv, zero, Mask4{2, 2, 4, 4}) *
                    __builtin_shuffle(pv, zero, Mask4{1, 2, 4, 4});
  sm.raw0 += pv;  // (x, y, z, l)
  sm.raw1 += q1;
  sm.raw2 += q2;
  if constexpr (kPixelRays) {
    // The free-space basis of the ray 0 -> p (the reference's hot path), lane by lane the same
    // arithmetic as FreeBasisSums::addRay with weight 1; c points at the point's coefficients
    // r, a, b, a r^2, b r^3, one per 4 floats (ScanlineSegmenter::preparePoints).
    const float r = c[0], a = c[4], b = c[8], csb = c[12], cjb = c[16];
    sm.re0 += pv * Lanes4{a, a, a, 1.0f};  // (a x, a y, a z, l)
    sm.re1 += b * q1;
    sm.re2 += b * q2;
    sm.b0 += pv * Lanes4{csb, csb, csb, r};  // (csb x, csb y, csb z, l r)
    sm.b1 += cjb * q1;
    sm.b2 += cjb * q2;
  } else {
    (void)c;
  }
}

// The candidate test of SS (spec 4.2 step 3) for one segment; `slope` is the segment's current
// slope (exact) or the one the approximation reads.
template <class Seg, class Tests>
[[gnu::always_inline]] inline bool segmentAccepts(const Seg& seg, const Lanes4& p, int u,
                                                  const Tests& t, int occ_x_t, int ncheck_t,
                                                  float slope, Count& n_stage1, Count& n_stage2) {
  if (u - seg.right_pixel > occ_x_t || !(seg.plane_width < t.max_len2)) return false;
  if (static_cast<int>(seg.n) <= ncheck_t) {
    ++n_stage1;  // stage 1: establish the trend
    return std::abs(p[2] - seg.right_point[2]) < t.t_z &&
           std::abs(p[0] - seg.right_point[0]) < t.t_x;
  }
  ++n_stage2;  // stage 2: the point continues z = z_L + (LineVec_z / LineVec_x)(x - x_L)
  const float z_est = seg.left_point[2] + slope * (p[0] - seg.left_point[0]);
  return std::abs(z_est - p[2]) < t.t_z;
}

}  // namespace

void ScanlineSegmenter::emit(int slot, std::vector<Segment>& out, Count& emitted,
                             Count& discarded) {
  const SlotState& seg = slots_[static_cast<std::size_t>(slot)];
  if (static_cast<int>(seg.n) > p_.sparse_t) {
    Segment& o = out.emplace_back();  // sums zero until accumulateSums
    o.n = seg.n;
    o.left_point = {seg.left_point[0], seg.left_point[1], seg.left_point[2]};
    o.right_point = {seg.right_point[0], seg.right_point[1], seg.right_point[2]};
    o.left_pixel = seg.left_pixel;
    o.right_pixel = seg.right_pixel;
    o.line_vec = {seg.line_vec[0], seg.line_vec[1], seg.line_vec[2]};
    o.slope = seg.slope;
    o.plane_width = seg.plane_width;
    o.depth_idx = seg.depth_idx;
    instance_out_[static_cast<std::size_t>(slot_instance_[static_cast<std::size_t>(slot)])] =
        static_cast<int>(out.size() - 1);
    ++emitted;
  } else {
    ++discarded;
  }
}

// Compiled twice, for AVX2 and for the baseline x86-64 ISA, and chosen once at load time by the
// CPU (GCC target_clones, an ifunc): the three passes are inlined into each clone. Both clones
// execute the same IEEE operations in the same order (no FMA: -ffp-contract=off, and AVX2 does
// not enable FMA), so the results are bit-identical; the AVX2 clone only encodes them better
// (three-operand VEX forms, fewer register moves): decision 0016.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void ScanlineSegmenter::processRow(const std::vector<RowPoint>& points, std::vector<Segment>& out,
                                   SegmentationCounters& c) {
  // Separate passes over the row's points with the same result as one: the SS decisions depend
  // only on the scanline geometry, never on the sums, and each segment's sums are accumulated
  // in the order its points were added.
  if (pixel_rays_) {
    preparePoints<true>(points);
  } else {
    preparePoints<false>(points);
  }
  if (approximate_slope_) {
    segmentRow<true>(points, out, c);
  } else {
    segmentRow<false>(points, out, c);
  }
  if (pixel_rays_) {
    accumulateSums<true>(out);
  } else {
    accumulateSums<false>(out);
  }
}

template <bool kPixelRays>
[[gnu::always_inline]] inline void ScanlineSegmenter::preparePoints(
    const std::vector<RowPoint>& points) {
  static_assert(sizeof(RowPoint) == 16 && offsetof(RowPoint, p) == 0);
  static_assert(sizeof(PointTests) == 16 && offsetof(PointTests, depth_idx) == 12);
  const std::size_t np = points.size();
  lanes_.resize(np);
  tests_.resize(np);
  // Pixel rays: per block of 4 points, 4 floats each of r, a, b, a r^2, b r^3 (one pointer and
  // constant offsets for both passes).
  coef_.resize(kPixelRays ? ((np + 3) & ~std::size_t{3}) * kCoefsPerPoint : 0);
  float* const coef = coef_.data();
  const RowPoint* pts = points.data();
  Lanes4* lanes = lanes_.data();
  PointTests* tests = tests_.data();
  const float* upper = slabs_->upperBounds().data();
  const float* length = slabs_->lengths().data();
  int last_idx = 0;
  const Lanes4 s_over_f = splat4(s_over_f_), noise_floor = splat4(p_.noise_floor),
               line_t = splat4(p_.line_t), noise_thresh = splat4(p_.noise_thresh);
  auto clamp4 = [](Lanes4 t, Lanes4 lo, Lanes4 hi) {
    const Lanes4 m = t > lo ? t : lo;
    return m < hi ? m : hi;
  };

  // Four points per vector operation, the scalar formulas lane by lane: the thresholds
  // t_x = clamp((s/f) z^2), t_z = clamp(6 (s/f) z^2), l = sqrt((xx + yy) + zz), and the sums'
  // coefficients r = 1/z, a = 0.5 l, b = l (1/3), a r^2 = a (r r), b r^3 = b ((r r) r). The
  // points are stored as (x, y, z, l). `valid` < 4 only for the row's last block, whose missing
  // points repeat its last one: their lanes are computed and dropped (the coefficient array is
  // padded to a multiple of 4 points), so no scalar copy of the formulas is needed for the tail.
  auto block = [&](const RowPoint* four, std::size_t i, std::size_t valid)
      __attribute__((always_inline)) {
    Lanes4 p0, p1, p2, p3;  // (x, y, z, column bits) each
    std::memcpy(&p0, four + 0, sizeof p0);
    std::memcpy(&p1, four + 1, sizeof p1);
    std::memcpy(&p2, four + 2, sizeof p2);
    std::memcpy(&p3, four + 3, sizeof p3);
    const Lanes4 t0 = __builtin_shuffle(p0, p1, Mask4{0, 4, 1, 5});  // x0 x1 y0 y1
    const Lanes4 t1 = __builtin_shuffle(p2, p3, Mask4{0, 4, 1, 5});  // x2 x3 y2 y3
    const Lanes4 t2 = __builtin_shuffle(p0, p1, Mask4{2, 6, 2, 6});  // z0 z1 . .
    const Lanes4 t3 = __builtin_shuffle(p2, p3, Mask4{2, 6, 2, 6});  // z2 z3 . .
    const Lanes4 x = __builtin_shuffle(t0, t1, Mask4{0, 1, 4, 5});
    const Lanes4 y = __builtin_shuffle(t0, t1, Mask4{2, 3, 6, 7});
    const Lanes4 z = __builtin_shuffle(t2, t3, Mask4{0, 1, 4, 5});
    const Lanes4 t_x_raw = s_over_f * (z * z);
    const Lanes4 t_x = clamp4(t_x_raw, noise_floor, line_t);
    const Lanes4 t_z = clamp4(6.0f * t_x_raw, noise_floor, noise_thresh);
    const Lanes4 l = sqrt4((x * x + y * y) + z * z);
    const Lanes4 q[4] = {
        __builtin_shuffle(p0, l, Mask4{0, 1, 2, 4}), __builtin_shuffle(p1, l, Mask4{0, 1, 2, 5}),
        __builtin_shuffle(p2, l, Mask4{0, 1, 2, 6}), __builtin_shuffle(p3, l, Mask4{0, 1, 2, 7})};
    for (std::size_t k = 0; k < valid; ++k)
      lanes[i + k] = q[k];
    if constexpr (kPixelRays) {
      const Lanes4 r = Lanes4{1.0f, 1.0f, 1.0f, 1.0f} / z;
      const Lanes4 r2 = r * r;
      const Lanes4 a = 0.5f * l;
      const Lanes4 b = l * (1.0f / 3.0f);
      const Lanes4 vsb = a * r2, vjb = b * (r2 * r);
      float* const c = coef + i * kCoefsPerPoint;
      std::memcpy(c + 0, &r, sizeof r);
      std::memcpy(c + 4, &a, sizeof a);
      std::memcpy(c + 8, &b, sizeof b);
      std::memcpy(c + 12, &vsb, sizeof vsb);
      std::memcpy(c + 16, &vjb, sizeof vjb);
    }
    // The slab of each point: neighbouring pixels are usually all in the slab of the last one
    // (one vector test); otherwise each point looks its slab up, trying the last index first.
    Lanes4 len2;
    Mask4 idx;
    const Mask4 in_last =
        (z <= splat4(upper[last_idx])) &
        (last_idx == 0 ? Mask4{-1, -1, -1, -1} : (z > splat4(upper[last_idx - 1])));
    if (allLanes(in_last)) {
      const float max_len = length[last_idx];
      len2 = splat4(max_len * max_len);
      idx = Mask4{last_idx, last_idx, last_idx, last_idx};
    } else {
      for (std::size_t k = 0; k < 4; ++k) {
        const float zk = z[k];
        if (!(zk <= upper[last_idx] && (last_idx == 0 || zk > upper[last_idx - 1]))) {
          last_idx = slabs_->depthIndex(zk);
        }
        const float max_len = length[last_idx];
        len2[k] = max_len * max_len;
        idx[k] = last_idx;
      }
    }
    Lanes4 t[4];
    transpose4(t_x, t_z, len2, std::bit_cast<Lanes4>(idx), t);  // depth_idx: its bits
    for (std::size_t k = 0; k < valid; ++k)
      std::memcpy(&tests[i + k], &t[k], sizeof t[k]);
  };
  std::size_t i = 0;
  for (; i + 4 <= np; i += 4)
    block(&pts[i], i, 4);
  if (i < np) {
    RowPoint tail[4];
    for (std::size_t k = 0; k < 4; ++k)
      tail[k] = pts[i + k < np ? i + k : np - 1];
    block(tail, i, np - i);
  }
}

template <bool kPixelRays>
[[gnu::always_inline]] inline void ScanlineSegmenter::accumulateSums(
    std::vector<Segment>& out) const {
  const Lanes4* pts = lanes_.data();
  const float* const coef = coef_.data();
  // SegmentSums' (w, x, y, z) blocks <-> the (x, y, z, w) order of addSums.
  auto in = [](Lanes4 v) { return __builtin_shuffle(v, Mask4{1, 2, 3, 0}); };
  auto back = [](Lanes4 v) { return __builtin_shuffle(v, Mask4{3, 0, 1, 2}); };
  for (const PointRun& run : runs_) {
    const int k = instance_out_[static_cast<std::size_t>(run.instance)];
    if (k < 0) continue;  // a discarded segment: nothing reads its sums
    SegmentSums& dst = out[static_cast<std::size_t>(k)].sums;
    SegmentSums acc = dst;
    acc.raw0 = in(acc.raw0);
    if constexpr (kPixelRays) {
      acc.re0 = in(acc.re0);
      acc.b0 = in(acc.b0);
    }
    for (int i = run.begin; i < run.end; ++i) {
      const std::size_t u = static_cast<std::size_t>(i);
      addSums<kPixelRays>(pts[u], coef + (u & ~std::size_t{3}) * kCoefsPerPoint + (u & 3), acc);
    }
    acc.raw0 = back(acc.raw0);
    if constexpr (kPixelRays) {
      acc.re0 = back(acc.re0);
      acc.b0 = back(acc.b0);
    }
    dst = acc;
  }
}

// Extends `hot` from point i; true if a point rejected it, false at the end of the row.
template <bool kApproximate>
[[gnu::always_inline]] inline bool ScanlineSegmenter::extendStage2(
    SlotState& hot, SlopeHistory* hist, const Lanes4* lanes, const PointTests* tests,
    const RowPoint* pts, std::size_t np, int occ_x_t, int lag, std::size_t& i, Count& n_stage2) {
  // Stage 2 (N > ncheck_t, for good): the same test and update with N, the stage-2
  // counter and the last point kept out of the loop (N only grows, so every test that gets
  // past the gap and width checks is a stage-2 test).
  const std::size_t begin2 = i;
  Count stage2_rejects = 0;
  bool rejected = false;
  Lanes4 last = hot.right_point;
  const float left_x = hot.left_point[0], left_z = hot.left_point[2];
  while (i < np) {
    const Lanes4 q = lanes[i];
    const int v = pts[i].u;
    const PointTests& tq = tests[i];
    if (v - hot.right_pixel > occ_x_t || !(hot.plane_width < tq.max_len2)) {
      rejected = true;
      break;
    }
    const float slope = kApproximate ? hist->asOf(v - lag).slope : hot.slope;
    const float z_est = left_z + slope * (q[0] - left_x);
    if (!(std::abs(z_est - q[2]) < tq.t_z)) {
      rejected = true;
      stage2_rejects = 1;
      break;
    }
    if (tq.depth_idx < hot.depth_idx) hot.depth_idx = tq.depth_idx;
    const Lanes4 dp = q - hot.left_point;
    hot.line_vec += dp;
    hot.slope = hot.line_vec[2] / hot.line_vec[0];
    hot.right_pixel = v;
    last = q;
    const Lanes4 dd = dp * dp;
    hot.plane_width = (dd[0] + dd[1]) + dd[2];
    if constexpr (kApproximate) hist->push(v, hot.slope, lag);
    ++i;
  }
  hot.n += static_cast<std::uint32_t>(i - begin2);
  hot.right_point = last;
  n_stage2 += (i - begin2) + stage2_rejects;
  return rejected;
}

template <bool kApproximate>
[[gnu::always_inline]] inline void ScanlineSegmenter::segmentRow(
    const std::vector<RowPoint>& points, std::vector<Segment>& out, SegmentationCounters& c) {
  out.clear();
  runs_.clear();
  instance_out_.clear();
  int count = 0;  // order_[0..count) in use, order_[0] = newest
  int n_free = static_cast<int>(free_slots_.size());
  for (int k = 0; k < n_free; ++k)
    free_slots_[static_cast<std::size_t>(k)] = k;
  const int beta = p_.max_incomplete_clusters;
  const int occ_x_t = p_.occ_x_t, ncheck_t = p_.ncheck_t, lag = p_.slope_lag_pixels;
  // Counters in locals (a memory counter update per pixel would cost more than the pixel).
  Count n_checks = 0, n_stage1 = 0, n_stage2 = 0, n_accepts = 0, n_created = 0, n_evicted = 0;
  Count n_emitted = 0, n_discarded = 0;
  const Lanes4* lanes = lanes_.data();
  const PointTests* tests = tests_.data();
  const RowPoint* pts = points.data();
  const std::size_t np = points.size();
  std::size_t i = 0;
  int first_candidate = 0;  // 1 after the fast path's own rejection of the newest segment
  while (i < np) {
    const Lanes4 p = lanes[i];
    const int u = pts[i].u;
    const PointTests& t = tests[i];
    int taken = -1;
    for (int qi = first_candidate; qi < count; ++qi) {
      const std::size_t s = static_cast<std::size_t>(order_[static_cast<std::size_t>(qi)]);
      SlotState& seg = slots_[s];
      ++n_checks;
      const float slope = kApproximate ? hist_[s].asOf(u - lag).slope : seg.slope;
      if (segmentAccepts(seg, p, u, t, occ_x_t, ncheck_t, slope, n_stage1, n_stage2)) {
        addPoint(p, u, t.depth_idx, seg);
        if constexpr (kApproximate) hist_[s].push(u, seg.slope, lag);
        ++n_accepts;
        const int inst = slot_instance_[s];
        const int pi = static_cast<int>(i);
        if (!runs_.empty() && runs_.back().instance == inst && runs_.back().end == pi) {
          ++runs_.back().end;
        } else {
          runs_.push_back({inst, pi, pi + 1});
        }
        taken = qi;
        break;  // the first accepting segment (newest first) wins
      }
    }
    first_candidate = 0;
    if (taken < 0) {
      // A new segment at the front; evict the oldest when the queue exceeds beta.
      const int s = free_slots_[static_cast<std::size_t>(--n_free)];
      SlotState& seg = slots_[static_cast<std::size_t>(s)];
      seg = SlotState{};
      addPoint(p, u, t.depth_idx, seg);
      if constexpr (kApproximate) {
        hist_[static_cast<std::size_t>(s)] = SlopeHistory{};
        hist_[static_cast<std::size_t>(s)].push(u, seg.slope, lag);
      }
      const int inst = static_cast<int>(instance_out_.size());
      slot_instance_[static_cast<std::size_t>(s)] = inst;
      instance_out_.push_back(-1);
      runs_.push_back({inst, static_cast<int>(i), static_cast<int>(i) + 1});
      for (int qi = count; qi > 0; --qi) {
        order_[static_cast<std::size_t>(qi)] = order_[static_cast<std::size_t>(qi - 1)];
      }
      order_[0] = s;
      ++count;
      ++n_created;
      if (count > beta) {
        const int old = order_[static_cast<std::size_t>(count - 1)];
        ++n_evicted;
        emit(old, out, n_emitted, n_discarded);
        free_slots_[static_cast<std::size_t>(n_free++)] = old;
        --count;
      }
      taken = 0;
    }
    ++i;
    if (taken != 0) continue;
    // Fast path: while the newest segment keeps accepting the next points, no other segment is
    // consulted (it is tested first), so its state can live in registers. The tests and the
    // update are those of the general path (the segment has >= 1 point, so addPoint's first-
    // point case cannot occur; p - p_L serves both LineVec and the plane width, whose square
    // is the same for p_L - p). A point it rejects continues with the next segment of the
    // queue (first_candidate = 1: that test is already counted). Point i - 1 went to the newest
    // segment, so the last run is its run.
    const std::size_t front_slot = static_cast<std::size_t>(order_[0]);
    SlotState& front = slots_[front_slot];
    SlotState hot = front;
    SlopeHistory* hist = kApproximate ? &hist_[front_slot] : nullptr;
    const std::size_t begin = i;
    bool rejected = false;
    // Stage 1 (N <= ncheck_t): the full test and update.
    while (i < np && static_cast<int>(hot.n) <= ncheck_t) {
      const Lanes4 q = lanes[i];
      const int v = pts[i].u;
      const PointTests& tq = tests[i];
      const float slope = kApproximate ? hist->asOf(v - lag).slope : hot.slope;
      if (!segmentAccepts(hot, q, v, tq, occ_x_t, ncheck_t, slope, n_stage1, n_stage2)) {
        rejected = true;
        break;
      }
      if (tq.depth_idx < hot.depth_idx) hot.depth_idx = tq.depth_idx;
      hot.n += 1;
      const Lanes4 dp = q - hot.left_point;
      hot.line_vec += dp;
      hot.slope = hot.line_vec[2] / hot.line_vec[0];
      hot.right_pixel = v;
      hot.right_point = q;
      const Lanes4 dd = dp * dp;
      hot.plane_width = (dd[0] + dd[1]) + dd[2];
      if constexpr (kApproximate) hist->push(v, hot.slope, lag);
      ++i;
    }
    if (!rejected && i < np) {
      rejected =
          extendStage2<kApproximate>(hot, hist, lanes, tests, pts, np, occ_x_t, lag, i, n_stage2);
    }
    if (rejected) {
      first_candidate = 1;
      ++n_checks;
    }
    n_checks += i - begin;
    n_accepts += i - begin;
    runs_.back().end = static_cast<int>(i);
    front = hot;
  }
  // End of the row: remaining segments, newest first.
  for (int qi = 0; qi < count; ++qi) {
    emit(order_[static_cast<std::size_t>(qi)], out, n_emitted, n_discarded);
  }
  c.rows += 1;
  c.points += np;
  c.candidate_checks += n_checks;
  c.stage1_tests += n_stage1;
  c.stage2_tests += n_stage2;
  c.accepts += n_accepts;
  c.segments_created += n_created;
  c.segments_evicted += n_evicted;
  c.segments_emitted += n_emitted;
  c.segments_discarded += n_discarded;
  c.basis_updates += pixel_rays_ ? np : 0;
}

}  // namespace gleanmer::gmmap
