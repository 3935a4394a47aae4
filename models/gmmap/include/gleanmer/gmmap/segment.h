#pragma once
// Line segments (SS output) and incomplete occupied clusters (SF state) share one record, as in
// the reference code (GMMmetadata_c): raw sums of the points plus the scanline geometry that the
// SS and SF tests use, plus the free-space basis sums of the baseline (pixel-rays) method.

#include <array>
#include <cmath>
#include <cstdint>

#include "gleanmer/gmmap/lanes4.h"
#include "gleanmer/gmmap/math3.h"

namespace gleanmer::gmmap {

// Free-space basis sums of a segment or cluster (docs/gmmap.md section 1). For the rays from the
// camera to points p with length l = |p| and depth z = p_z:
//   "ray ends": w_re = sum l, s_re = sum l/2 p, j_re = sum l/3 p p^T
//   "basis":    w_b = sum l/z, s_b = sum l/2 p / z^2, j_b = sum l/3 p p^T / z^3
struct FreeBasisSums {
  float w_re = 0.0f;
  Vec3 s_re;
  Sym3 j_re;
  float w_b = 0.0f;
  Vec3 s_b;
  Sym3 j_b;

  // Adds the ray 0 -> p with weight `weight` (1 for a pixel, N/K for a representative ray).
  // Arithmetic (docs/decisions/0007): with l = |p|, r = 1/p_z and the scalar coefficients
  //   a = l/2, b = l * (1/3), the sums get  w_re += weight*l,  s_re += (weight*a) p,
  //   j_re += (weight*b) p p^T,  w_b += weight*(l*r),  s_b += (weight*(a*r*r)) p,
  //   j_b += (weight*(b*r*r*r)) p p^T  (one division per ray).
  void addRay(const Vec3& p, float weight) {
    const float xx = p.x * p.x, yy = p.y * p.y, zz = p.z * p.z;
    const float yx = p.y * p.x, zx = p.z * p.x, zy = p.z * p.y;
    const float l = std::sqrt(xx + yy + zz);
    const float r = 1.0f / p.z;
    const float r2 = r * r;
    const float a = 0.5f * l;
    const float b = l * (1.0f / 3.0f);
    const float cw = weight * l, cs = weight * a, cj = weight * b;
    const float cwb = weight * (l * r), csb = weight * (a * r2), cjb = weight * (b * (r2 * r));
    w_re += cw;
    s_re.x += cs * p.x;
    s_re.y += cs * p.y;
    s_re.z += cs * p.z;
    j_re.xx += cj * xx;
    j_re.yx += cj * yx;
    j_re.yy += cj * yy;
    j_re.zx += cj * zx;
    j_re.zy += cj * zy;
    j_re.zz += cj * zz;
    w_b += cwb;
    s_b.x += csb * p.x;
    s_b.y += csb * p.y;
    s_b.z += csb * p.z;
    j_b.xx += cjb * xx;
    j_b.yx += cjb * yx;
    j_b.yy += cjb * yy;
    j_b.zx += cjb * zx;
    j_b.zy += cjb * zy;
    j_b.zz += cjb * zz;
  }

  void add(const FreeBasisSums& o) {
    w_re += o.w_re;
    s_re += o.s_re;
    j_re += o.j_re;
    w_b += o.w_b;
    s_b += o.s_b;
    j_b += o.j_b;
  }
};

// The slope LineVec_z / LineVec_x of a segment after each of its last accepted points, with the
// column of that point: what the SS unit's 1-cycle approximation reads (SlopeMode::kApproximate).
struct SlopeHistory {
  static constexpr int kCapacity = 16;
  struct Entry {
    int column = 0;
    float slope = 0.0f;
  };
  std::array<Entry, kCapacity> entries{};
  int count = 0;  // valid entries (<= capacity)
  int head = 0;   // index of the newest entry

  static_assert((kCapacity & (kCapacity - 1)) == 0, "ring index by mask");
  static constexpr int kMask = kCapacity - 1;

  void push(int column, float slope, int keep) {
    head = (head + 1) & kMask;
    entries[static_cast<std::size_t>(head)] = {column, slope};
    if (count < keep) ++count;
  }
  // The newest state whose column is <= max_column; the oldest kept state if there is none.
  const Entry& asOf(int max_column) const {
    int idx = head;
    for (int i = 0; i < count; ++i) {
      const Entry& e = entries[static_cast<std::size_t>(idx)];
      if (e.column <= max_column || i == count - 1) return e;
      idx = (idx - 1) & kMask;
    }
    return entries[static_cast<std::size_t>(head)];
  }
};

// The per-point sums of a segment or cluster, three blocks of three vectors (raw*, re*, b*; a
// pixel updates its 30 sums with 9 vector operations instead of 30 scalar ones):
//   [c_w, c_s x, c_s y, c_s z], [c_j xx, c_j yx, c_j yy, c_j zx], [c_j zy, c_j zz, 0, 0]
// raw: (c_w, c_s, c_j) = (l, 1, 1): W = sum l, S = sum p, J = sum p p^T
// re:  (l, a, b), b: (l r, a r^2, b r^3) with l = |p|, r = 1/z, a = l/2, b = l * (1/3): the
//      free-space basis of FreeBasisSums::addRay (pixel-rays method only).
struct SegmentSums {
  Lanes4 raw0 = {}, raw1 = {}, raw2 = {};
  Lanes4 re0 = {}, re1 = {}, re2 = {};
  Lanes4 b0 = {}, b1 = {}, b2 = {};

  void add(const SegmentSums& o) {
    raw0 += o.raw0;
    raw1 += o.raw1;
    raw2 += o.raw2;
    re0 += o.re0;
    re1 += o.re1;
    re2 += o.re2;
    b0 += o.b0;
    b1 += o.b1;
    b2 += o.b2;
  }
};

// The state scanline segmentation reads and writes per pixel.
struct SegmentCore {
  // Sums of the points: N, W = sum |p|, S = sum p, J = sum p p^T (in sums.raw*).
  std::uint32_t n = 0;
  SegmentSums sums;
  // Scanline geometry.
  Vec3 left_point;   // first point
  Vec3 right_point;  // last point
  int left_pixel = 0;
  int right_pixel = 0;
  Vec3 line_vec;             // sum over points i >= 2 of (p_i - p_L)
  float slope = 0.0f;        // line_vec.z / line_vec.x, the stage-2 prediction slope
  float plane_width = 0.0f;  // |p_L - p_latest|^2
  int depth_idx = 0;         // smallest slab index of the points

  float w() const { return sums.raw0[0]; }
  Vec3 s() const { return {sums.raw0[1], sums.raw0[2], sums.raw0[3]}; }
  Sym3 j() const {
    return {sums.raw1[0], sums.raw1[1], sums.raw1[2], sums.raw1[3], sums.raw2[0], sums.raw2[1]};
  }
  // The baseline free-space basis sums (zero unless FreeBasesMethod::kPixelRays).
  FreeBasisSums basis() const {
    FreeBasisSums f;
    f.w_re = sums.re0[0];
    f.s_re = {sums.re0[1], sums.re0[2], sums.re0[3]};
    f.j_re = {sums.re1[0], sums.re1[1], sums.re1[2], sums.re1[3], sums.re2[0], sums.re2[1]};
    f.w_b = sums.b0[0];
    f.s_b = {sums.b0[1], sums.b0[2], sums.b0[3]};
    f.j_b = {sums.b1[0], sums.b1[1], sums.b1[2], sums.b1[3], sums.b2[0], sums.b2[1]};
    return f;
  }
  Vec3 mean() const { return s() / static_cast<float>(n); }
};

struct Segment : SegmentCore {
  // Segment-fusion state (SF).
  Vec3 plane_vec;
  Vec3 up_mean;
  float plane_len = 0.0f;
  int num_lines = 1;
  bool updated = false;
};

}  // namespace gleanmer::gmmap
