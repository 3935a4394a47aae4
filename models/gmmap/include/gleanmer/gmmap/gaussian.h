#pragma once
// A map Gaussian as the kernels compute with it, and the operations on it: creation from sums
// (spec 4.4, 4.5), 2-sigma box, rigid transform (section 2), number-format quantisation, moment
// matching (section 5) and the regression weight (section 7).

#include <cstdint>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/float19.h"
#include "gleanmer/gmmap/math3.h"
#include "gleanmer/gmmap/params.h"
#include "gleanmer/gmmap/types.h"

namespace gleanmer::gmmap {

struct Gaussian {
  // N: pixel count (0 for free Gaussians). Saturates at kMaxCount.
  std::uint32_t n = 0;
  // W: sum of ray lengths (metres): the regression weight of both kinds.
  float w = 0.0f;
  Vec3 mean;
  Chol3 chol;  // covariance = chol chol^T
  bool is_free = false;
  bool near_obs = false;  // free Gaussian in the slab of its obstacle (reference flag)

  static constexpr std::uint32_t kMaxCount = (1u << 30) - 1u;  // record: 30 bits (float32)
};

bool operator==(const Gaussian& a, const Gaussian& b);

// Camera-to-world transform in the kernels' arithmetic.
struct RigidTransform {
  Mat3 r;
  Vec3 t;
};
RigidTransform toRigidTransform(const Pose& pose);
// Throws InputError ("pose of frame N: ...") if the rotation is not orthonormal with det +1
// (tolerance 1e-3 per element of R^T R - I) or any value is not finite.
void validatePose(const Pose& pose, const char* where);

// Occupied Gaussian from raw sums: mean = S / N, Sigma = (J - S S^T / N) / (N - 1), regularised.
// Returns false (and counts it) if no factorisation exists.
bool makeOccupiedGaussian(std::uint32_t n, float w, const Vec3& s, const Sym3& j, Gaussian& out,
                          GaussianCounters& c);
// Free Gaussian from ray-integral moments: mean = S / W, Sigma = J / W - mean mean^T.
bool makeFreeGaussian(float w, const Vec3& s, const Sym3& j, bool near_obs, Gaussian& out,
                      GaussianCounters& c);

// Axis-aligned box mean +- k * sqrt(diag Sigma), rounded to the number format (the box stored in
// the R-tree node). `k` = gau_bd_scale.
Box3 gaussianBox(const Gaussian& g, float k, NumberFormat fmt);

// Rounds the stored fields (N, W, mean; not the Cholesky factor) to the number format.
void quantizeGaussian(Gaussian& g, NumberFormat fmt);

// mean' = R mean + t, Sigma' = R Sigma R^T (factorised again, regularised if needed).
bool transformGaussian(const Gaussian& local, const RigidTransform& pose, Gaussian& out,
                       GaussianCounters& c);

// Moment-matching fusion of a and b (the reference's a.fuseCluster(b)): sums are added in the
// order a + b, N and W add, near_obs ORs, the kind is a's.
bool fuseGaussians(const Gaussian& a, const Gaussian& b, Gaussian& out, GaussianCounters& c);

// Sums of a Gaussian: occupied S = N mean, J = (N - 1) Sigma + N mean mean^T;
// free S = W mean, J = W Sigma + W mean mean^T.
void gaussianSums(const Gaussian& g, Vec3& s, Sym3& j);

// A Gaussian prepared for regression (once per fetched record): w(x) = (W / det L) exp(-d^2 / 2)
// with d^2 = |L^{-1}(x - mean)|^2 by forward substitution with the reciprocals of L's diagonal
// (no (2 pi)^{3/2}; decision 0007).
struct RegressionGaussian {
  Vec3 mean;
  float l10 = 0.0f, l20 = 0.0f, l21 = 0.0f;
  float i00 = 1.0f, i11 = 1.0f, i22 = 1.0f;  // 1 / l_ii
  float scale = 0.0f;                        // W / det L
  bool occupied = false;

  explicit RegressionGaussian(const Gaussian& g)
      : mean(g.mean),
        l10(g.chol.l10),
        l20(g.chol.l20),
        l21(g.chol.l21),
        i00(1.0f / g.chol.l00),
        i11(1.0f / g.chol.l11),
        i22(1.0f / g.chol.l22),
        scale(g.w / g.chol.detL()),
        occupied(!g.is_free) {}

  float weight(const Vec3& x) const {
    const Vec3 d = x - mean;
    const float y0 = d.x * i00;
    const float y1 = (d.y - l10 * y0) * i11;
    const float y2 = (d.z - l20 * y0 - l21 * y1) * i22;
    const float d2 = (y0 * y0 + y1 * y1) + y2 * y2;
    return scale * std::exp(-0.5f * d2);
  }
};

// Regression weight of one Gaussian at x (the same arithmetic as RegressionGaussian).
inline float regressionWeight(const Gaussian& g, const Vec3& x) {
  return RegressionGaussian(g).weight(x);
}

inline std::uint32_t saturatingAddCount(std::uint32_t a, std::uint32_t b) {
  const std::uint64_t s = static_cast<std::uint64_t>(a) + b;
  return s > Gaussian::kMaxCount ? Gaussian::kMaxCount : static_cast<std::uint32_t>(s);
}

}  // namespace gleanmer::gmmap
