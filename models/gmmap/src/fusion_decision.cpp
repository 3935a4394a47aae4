#include "gleanmer/gmmap/fusion_decision.h"

#include <algorithm>
#include <cmath>

#include "gleanmer/gmmap/hellinger.h"

namespace gleanmer::gmmap {

namespace {

MixtureComponent component(const Gaussian& g) {
  MixtureComponent m;
  m.mean = g.mean;
  m.chol = g.chol;
  m.weight = g.is_free ? g.w : static_cast<float>(g.n);
  return m;
}

// Product of the two largest side lengths (sides clamped at 0, docs/decisions/0008).
float largestFaceArea(const Box3& b) {
  const Vec3 s = boxSizes(b);
  float v[3] = {std::max(s.x, 0.0f), std::max(s.y, 0.0f), std::max(s.z, 0.0f)};
  std::sort(v, v + 3);
  return v[1] * v[2];
}

}  // namespace

bool acceptFusion(const FusionDecisionInputs& in, const GmmapParams& p, FusionCounters& fc,
                  HellingerCounters& hc) {
  const Gaussian& n = *in.n;
  const Gaussian& e = *in.e;
  const Gaussian& f = *in.f;
  const float a_free = p.hell_thresh_squard_free;
  const float a_occ = p.occupiedThresholdUncapped();
  const float cap = p.hell_thresh_squard_occ_cap;
  const float a_min = p.hell_thresh_squard_min;

  if (boxMaxSide(in.f_box) > p.maxBoxLength()) {
    // A "large Gaussian": the closed-form distance between n and e.
    fc.large_tests += 1;
    const float h2 = closedFormHellinger2(n.mean, n.chol, e.mean, e.chol, hc);
    if (f.is_free) return h2 <= std::fmin(a_free, p.hell_thresh_squard_oversized_gau);
    return h2 <= std::fmin(std::fmin(a_occ, cap), p.hell_thresh_squard_oversized_gau);
  }

  fc.unscented_tests += 1;
  const MixtureComponent fa[1] = {component(f)};
  const MixtureComponent ne[2] = {component(n), component(e)};
  const float d = unscentedHellinger2(fa, ne, hc);
  const Box3 inter = boxIntersection(in.n_box, in.e_box);
  const Box3 uni = boxUnion(in.n_box, in.e_box);
  const float s_r = boxVolumeClamped(inter) / boxVolumeClamped(uni);
  if (f.is_free) return d <= std::fmax((s_r * s_r) * a_free, a_min);
  if (d <= std::fmax(std::fmin((s_r * s_r) * a_occ, cap), a_min)) return true;

  // Occupied fallback: normal similarity of the two surfaces and the ratio of the largest faces.
  fc.fallback_tests += 1;
  const Vec3 nn = smallestEigenvector(n.chol.covariance(), hc);
  const Vec3 ne_ = smallestEigenvector(e.chol.covariance(), hc);
  const float nu = std::abs(dot(nn, ne_));
  const float s2 = largestFaceArea(inter) / largestFaceArea(uni);
  const float t = s2 * nu;
  return d <= std::fmax(std::fmin((t * t) * a_occ, cap), a_min);
}

}  // namespace gleanmer::gmmap
