#pragma once
// Squared Hellinger distances (docs/gmmap.md section 1): the closed form between two Gaussians, the
// 6-sigma-point unscented estimate between two mixtures, and the eigenvector of the smallest
// eigenvalue for the occupied fallback's normal similarity.

#include <span>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/math3.h"

namespace gleanmer::gmmap {

// One weighted component of a mixture (weight: W for free, N for occupied Gaussians).
struct MixtureComponent {
  Vec3 mean;
  Chol3 chol;
  float weight = 0.0f;
};

// H^2 = 1 - (|S0| |S1|)^{1/4} / |(S0 + S1)/2|^{1/2} exp(-1/8 dm^T ((S0 + S1)/2)^{-1} dm).
float closedFormHellinger2(const Vec3& mean0, const Chol3& chol0, const Vec3& mean1,
                           const Chol3& chol1, HellingerCounters& c);

// D = 1/2 sum_{c in a u b} (w_c / W) sum_{j=1..6} 1/6 (sqrt f_a(x_cj) - sqrt f_b(x_cj))^2 /
// f_m(x_cj) with sigma points x_cj = mean_c +- sqrt(3) L_c e_j (the centre point has weight 0),
// normalised pdfs, f_a and f_b the normalised mixtures, f_m the pooled one.
float unscentedHellinger2(std::span<const MixtureComponent> a, std::span<const MixtureComponent> b,
                          HellingerCounters& c);

// Unit eigenvector of the smallest eigenvalue of a symmetric matrix (cyclic Jacobi, fixed order).
Vec3 smallestEigenvector(const Sym3& m, HellingerCounters& c);

}  // namespace gleanmer::gmmap
