#pragma once
// Small fixed-size 3D arithmetic used by every GMMap kernel.
//
// The kernels do not use Eigen expressions for their arithmetic: every operation below is written
// out with a fixed evaluation order, so a result depends only on IEEE-754 float semantics (no
// reassociation, no FMA contraction: the library and its users compile with -ffp-contract=off)
// and never on how a compiler or Eigen version chooses to vectorise or unroll a reduction. That
// is what makes the golden model and the VP byte-identical (docs/decisions/0005).

#include <cmath>
#include <cstdint>

namespace gleanmer::gmmap {

struct Vec3 {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;

  float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 operator-(const Vec3& a, const Vec3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 operator*(float s, const Vec3& a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline Vec3 operator/(const Vec3& a, float s) {
  return {a.x / s, a.y / s, a.z / s};
}
inline Vec3& operator+=(Vec3& a, const Vec3& b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
inline Vec3& operator-=(Vec3& a, const Vec3& b) {
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
  return a;
}
inline bool operator==(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}
// ((a.x*b.x + a.y*b.y) + a.z*b.z)
inline float dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}

// Symmetric 3x3 matrix, lower triangle stored: (xx, yx, yy, zx, zy, zz).
struct Sym3 {
  float xx = 0.0f;
  float yx = 0.0f;
  float yy = 0.0f;
  float zx = 0.0f;
  float zy = 0.0f;
  float zz = 0.0f;

  // (i, j) with any order of i, j.
  float at(int i, int j) const {
    if (i < j) {
      const int t = i;
      i = j;
      j = t;
    }
    if (i == 0) return xx;
    if (i == 1) return j == 0 ? yx : yy;
    return j == 0 ? zx : (j == 1 ? zy : zz);
  }
};

inline Sym3 operator+(const Sym3& a, const Sym3& b) {
  return {a.xx + b.xx, a.yx + b.yx, a.yy + b.yy, a.zx + b.zx, a.zy + b.zy, a.zz + b.zz};
}
inline Sym3 operator-(const Sym3& a, const Sym3& b) {
  return {a.xx - b.xx, a.yx - b.yx, a.yy - b.yy, a.zx - b.zx, a.zy - b.zy, a.zz - b.zz};
}
inline Sym3 operator*(float s, const Sym3& a) {
  return {s * a.xx, s * a.yx, s * a.yy, s * a.zx, s * a.zy, s * a.zz};
}
inline Sym3 operator/(const Sym3& a, float s) {
  return {a.xx / s, a.yx / s, a.yy / s, a.zx / s, a.zy / s, a.zz / s};
}
inline Sym3& operator+=(Sym3& a, const Sym3& b) {
  a.xx += b.xx;
  a.yx += b.yx;
  a.yy += b.yy;
  a.zx += b.zx;
  a.zy += b.zy;
  a.zz += b.zz;
  return a;
}
inline bool operator==(const Sym3& a, const Sym3& b) {
  return a.xx == b.xx && a.yx == b.yx && a.yy == b.yy && a.zx == b.zx && a.zy == b.zy &&
         a.zz == b.zz;
}
// p p^T
inline Sym3 outer(const Vec3& p) {
  return {p.x * p.x, p.y * p.x, p.y * p.y, p.z * p.x, p.z * p.y, p.z * p.z};
}
// Lower triangle of a b^T: element (i, j), i >= j, is a_i * b_j (e.g. (N mean) mean^T).
inline Sym3 outerLower(const Vec3& a, const Vec3& b) {
  return {a.x * b.x, a.y * b.x, a.y * b.y, a.z * b.x, a.z * b.y, a.z * b.z};
}
// s * (p p^T): element (i, j) is s * (p_i * p_j), the order of the reference's "(l/3) * ppT".
inline Sym3 scaledOuter(float s, const Vec3& p) {
  return s * outer(p);
}

// Lower-triangular Cholesky factor L of a covariance (Sigma = L L^T), stored row by row:
// (l00, l10, l11, l20, l21, l22).
struct Chol3 {
  float l00 = 1.0f;
  float l10 = 0.0f;
  float l11 = 1.0f;
  float l20 = 0.0f;
  float l21 = 0.0f;
  float l22 = 1.0f;

  // det L = l00*l11*l22 = sqrt(det Sigma).
  float detL() const { return (l00 * l11) * l22; }
  // Column j of L.
  Vec3 column(int j) const {
    if (j == 0) return {l00, l10, l20};
    if (j == 1) return {0.0f, l11, l21};
    return {0.0f, 0.0f, l22};
  }
  // L^{-1} v by forward substitution.
  Vec3 solveLower(const Vec3& v) const {
    const float y0 = v.x / l00;
    const float y1 = (v.y - l10 * y0) / l11;
    const float y2 = (v.z - l20 * y0 - l21 * y1) / l22;
    return {y0, y1, y2};
  }
  // |L^{-1} v|^2 = v^T Sigma^{-1} v.
  float mahalanobis2(const Vec3& v) const {
    const Vec3 y = solveLower(v);
    return dot(y, y);
  }
  // Sigma = L L^T.
  Sym3 covariance() const {
    Sym3 s;
    s.xx = l00 * l00;
    s.yx = l10 * l00;
    s.yy = l10 * l10 + l11 * l11;
    s.zx = l20 * l00;
    s.zy = l20 * l10 + l21 * l11;
    s.zz = l20 * l20 + l21 * l21 + l22 * l22;
    return s;
  }
  // Diagonal of Sigma (variances per axis).
  Vec3 variances() const {
    return {l00 * l00, l10 * l10 + l11 * l11, l20 * l20 + l21 * l21 + l22 * l22};
  }
};

inline bool operator==(const Chol3& a, const Chol3& b) {
  return a.l00 == b.l00 && a.l10 == b.l10 && a.l11 == b.l11 && a.l20 == b.l20 && a.l21 == b.l21 &&
         a.l22 == b.l22;
}

// Plain Cholesky factorisation (the same column order as Eigen's unblocked LLT). Fails when a
// pivot is not strictly positive or not a number.
inline bool choleskyFactor(const Sym3& a, Chol3& l) {
  const float d0 = a.xx;
  if (!(d0 > 0.0f)) return false;
  l.l00 = std::sqrt(d0);
  l.l10 = a.yx / l.l00;
  l.l20 = a.zx / l.l00;
  const float d1 = a.yy - l.l10 * l.l10;
  if (!(d1 > 0.0f)) return false;
  l.l11 = std::sqrt(d1);
  l.l21 = (a.zy - l.l20 * l.l10) / l.l11;
  const float d2 = a.zz - (l.l20 * l.l20 + l.l21 * l.l21);
  if (!(d2 > 0.0f)) return false;
  l.l22 = std::sqrt(d2);
  return true;
}

// The reference code's regularisation (docs/gmmap.md section 1): if the factorisation fails, add
// 1e-5*I, and multiply the added term by 10 on each retry. The reference loops forever on a
// non-finite matrix; here the loop gives up after kMaxCholeskyRetries and reports failure (the
// caller drops the Gaussian and counts it).
inline constexpr int kMaxCholeskyRetries = 12;  // last added term: 1e-5 * 10^11 = 1e6 m^2

struct CholeskyResult {
  bool ok = false;
  int retries = 0;  // regularisation steps that were needed
};

inline CholeskyResult regularizedCholesky(Sym3 a, Chol3& l) {
  CholeskyResult r;
  if (choleskyFactor(a, l)) {
    r.ok = true;
    return r;
  }
  float small = 1e-5f;
  for (int i = 0; i < kMaxCholeskyRetries; ++i) {
    a.xx += small;
    a.yy += small;
    a.zz += small;
    ++r.retries;
    if (choleskyFactor(a, l)) {
      r.ok = true;
      return r;
    }
    small = 10.0f * small;
  }
  return r;
}

// Row-major 3x3 rotation (or any matrix).
struct Mat3 {
  float m[3][3] = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};
};

inline Vec3 operator*(const Mat3& r, const Vec3& v) {
  return {r.m[0][0] * v.x + r.m[0][1] * v.y + r.m[0][2] * v.z,
          r.m[1][0] * v.x + r.m[1][1] * v.y + r.m[1][2] * v.z,
          r.m[2][0] * v.x + r.m[2][1] * v.y + r.m[2][2] * v.z};
}

// R S R^T for symmetric S: T = R S, then (T R^T)_ij = sum_k T_ik R_jk, lower triangle only.
inline Sym3 rotateCovariance(const Mat3& r, const Sym3& s) {
  float t[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      t[i][j] = r.m[i][0] * s.at(0, j) + r.m[i][1] * s.at(1, j) + r.m[i][2] * s.at(2, j);
    }
  }
  auto e = [&](int i, int j) {
    return t[i][0] * r.m[j][0] + t[i][1] * r.m[j][1] + t[i][2] * r.m[j][2];
  };
  return {e(0, 0), e(1, 0), e(1, 1), e(2, 0), e(2, 1), e(2, 2)};
}

// Axis-aligned box [lo, hi] (inclusive, as the reference R-tree's intersects()).
struct Box3 {
  Vec3 lo;
  Vec3 hi;
};

inline bool operator==(const Box3& a, const Box3& b) {
  return a.lo == b.lo && a.hi == b.hi;
}

// Inclusive overlap test on every axis: (b.hi >= a.lo) && (a.hi >= b.lo).
inline bool boxesIntersect(const Box3& a, const Box3& b) {
  return b.hi.x >= a.lo.x && a.hi.x >= b.lo.x && b.hi.y >= a.lo.y && a.hi.y >= b.lo.y &&
         b.hi.z >= a.lo.z && a.hi.z >= b.lo.z;
}
inline bool boxContains(const Box3& b, const Vec3& p) {
  return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z &&
         p.z <= b.hi.z;
}
inline float fminf2(float a, float b) {
  return b < a ? b : a;
}
inline float fmaxf2(float a, float b) {
  return b > a ? b : a;
}
// Smallest box containing both (Eigen's AlignedBox::extend/merged).
inline Box3 boxUnion(const Box3& a, const Box3& b) {
  return {{fminf2(a.lo.x, b.lo.x), fminf2(a.lo.y, b.lo.y), fminf2(a.lo.z, b.lo.z)},
          {fmaxf2(a.hi.x, b.hi.x), fmaxf2(a.hi.y, b.hi.y), fmaxf2(a.hi.z, b.hi.z)}};
}
inline Box3 boxIntersection(const Box3& a, const Box3& b) {
  return {{fmaxf2(a.lo.x, b.lo.x), fmaxf2(a.lo.y, b.lo.y), fmaxf2(a.lo.z, b.lo.z)},
          {fminf2(a.hi.x, b.hi.x), fminf2(a.hi.y, b.hi.y), fminf2(a.hi.z, b.hi.z)}};
}
inline Vec3 boxSizes(const Box3& b) {
  return b.hi - b.lo;
}
inline float boxMaxSide(const Box3& b) {
  const Vec3 s = boxSizes(b);
  return fmaxf2(fmaxf2(s.x, s.y), s.z);
}
// Volume with every side clamped at 0 (an empty intersection has volume 0; docs/decisions/0008).
inline float boxVolumeClamped(const Box3& b) {
  const Vec3 s = boxSizes(b);
  return (fmaxf2(s.x, 0.0f) * fmaxf2(s.y, 0.0f)) * fmaxf2(s.z, 0.0f);
}

}  // namespace gleanmer::gmmap
