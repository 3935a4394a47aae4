#include "gleanmer/accel/construction_operations.h"

namespace gleanmer::accel::ops {

// Columns: add, mul, div, sqrt, exp, cmp. `ops` are the recipe's operations; `depth` the units on
// the longest dependency chain, counted from the recipe's note (independent lanes of a step, e.g.
// the six box compares, are one step).
constexpr bool kChained = true;
constexpr bool kStreamed = false;

// W, S, J from the basis sums (mul, sub), mu = S/W (div, mul), Sigma = J/W - mu mu^T (mul, sub),
// box mu +- 2 sqrt(diag) (sqrt, mul, add).
const OperationProfile kSlabMoment{"fusion", "slab_moment", {22, 28, 1, 3, 0, 0},
                                   {3, 4, 1, 1, 0, 0}, kStreamed};
const OperationProfile kBoxTest{"fusion", "box_test", {0, 0, 0, 0, 0, 6}, {0, 0, 0, 0, 0, 1},
                                kStreamed};
// Sums (add), mu/Sigma (div, mul, mul, sub), box (sqrt, mul, add), side vs max_bbox_len (cmp).
const OperationProfile kCandidate{"fusion", "candidate", {25, 18, 1, 3, 0, 3}, {3, 3, 1, 1, 0, 1},
                                  kStreamed};
const OperationProfile kFreeGaussian{"fusion", "free_gaussian_created", {6, 15, 1, 0, 0, 1},
                                     {1, 2, 1, 0, 0, 1}, kStreamed};
// The test waits for its last point: that point's evaluation (5 add, 7 mul, exp), its divergence
// term (3 add, 3 mul, sqrt, div) and the decision (add, mul, div, 2 cmp).
const OperationProfile kUnscentedTest{"fusion", "hellinger_unscented", {6, 9, 2, 0, 0, 13},
                                      {9, 11, 2, 1, 1, 2}, kChained};
const OperationProfile kSigmaPoint{"fusion", "sigma_point", {8, 9, 1, 2, 0, 0},
                                   {3, 2, 1, 1, 0, 0}, kStreamed};
// d = x - mu, forward substitution (3 dependent rows), |y|^2, x -1/2, exp, x weight.
const OperationProfile kPointEvaluation{"fusion", "point_evaluation", {8, 11, 0, 0, 1, 0},
                                        {5, 7, 0, 0, 1, 0}, kStreamed};
// Mean covariance, its Cholesky (3 dependent columns), solve, |y|^2, determinant ratio, exp, cmp.
const OperationProfile kClosedFormTest{"fusion", "hellinger_closed_form", {19, 33, 7, 6, 1, 1},
                                       {9, 9, 4, 4, 1, 1}, kChained};
// Cyclic Jacobi: 9 dependent rotations (per rotation 4 add, 4 mul, 1 div, 2 sqrt deep), then the
// normal similarity (1 add, 2 mul, 1 div).
const OperationProfile kEigenDecomposition{"fusion", "eigen_decomposition", {137, 259, 10, 18, 0, 0},
                                           {37, 38, 10, 18, 0, 0}, kChained};
// R mu + t and R Sigma R^T (2 mul, 4 add deep), box.
const OperationProfile kTransform{"fusion", "transform", {45, 57, 0, 3, 0, 0}, {5, 3, 0, 1, 0, 0},
                                  kStreamed};
// Both Gaussians to sums, add, back to mu/Sigma, box; the fused candidate feeds its test.
const OperationProfile kMomentMatch{"fusion", "moment_match", {35, 66, 2, 3, 0, 0},
                                    {4, 6, 1, 1, 0, 0}, kChained};
// 3x3 Cholesky: sqrt, div, mul, sub per column (3 dependent columns).
const OperationProfile kFusionCholesky{"fusion", "cholesky", {4, 6, 6, 3, 0, 0},
                                       {3, 2, 3, 3, 0, 0}, kChained};

const OperationProfile kOverlapTest{"sf", "overlap_test", {0, 0, 1, 0, 0, 1}, {0, 0, 1, 0, 0, 1},
                                    kStreamed};
// Plane length and (u.v)^2 > |u|^2 |v|^2 angle^2: the segment's decision waits for it.
const OperationProfile kParallelTest{"sf", "parallel_test", {3, 8, 0, 0, 0, 2},
                                     {2, 3, 0, 0, 0, 1}, kChained};
const OperationProfile kOnplaneSingle{"sf", "onplane_single", {1, 3, 2, 0, 0, 1},
                                      {1, 2, 1, 0, 0, 1}, kChained};
// Means (div, mul), n = LineVec x PlaneVec (mul, sub), (n.(mu - m))^2 (sub, mul, 2 add, mul).
const OperationProfile kOnplanePlane{"sf", "onplane_plane", {10, 20, 2, 0, 0, 1},
                                     {4, 4, 1, 0, 0, 1}, kChained};
// The next segment may merge into the same cluster: the sums are a chain.
const OperationProfile kMerge{"sf", "merge", {21, 3, 0, 0, 0, 0}, {2, 1, 0, 0, 0, 0}, kChained};
const OperationProfile kOccupiedGaussian{"sf", "gaussian_created", {12, 24, 2, 3, 0, 0},
                                         {2, 4, 1, 1, 0, 0}, kStreamed};
const OperationProfile kSfCholesky{"sf", "cholesky", {4, 6, 6, 3, 0, 0}, {3, 2, 3, 3, 0, 0},
                                   kStreamed};

// q = mu +- sqrt(3) L e_i, z test, |q|, q q^T, ray sums (1/z, l r, ...), accumulate.
const OperationProfile kRaySampled{"fgbg", "ray_sampled", {25, 39, 1, 1, 0, 1},
                                   {4, 5, 1, 1, 0, 1}, kStreamed};
const OperationProfile kBasisCreated{"fgbg", "basis_created", {1, 0, 0, 0, 0, 4},
                                     {1, 0, 0, 0, 0, 2}, kStreamed};

const std::vector<const OperationProfile*>& all() {
  static const std::vector<const OperationProfile*> v = {
      &kSlabMoment,    &kBoxTest,        &kCandidate,       &kFreeGaussian,    &kUnscentedTest,
      &kSigmaPoint,    &kPointEvaluation, &kClosedFormTest, &kEigenDecomposition,
      &kTransform,     &kMomentMatch,    &kFusionCholesky,  &kOverlapTest,     &kParallelTest,
      &kOnplaneSingle, &kOnplanePlane,   &kMerge,           &kOccupiedGaussian, &kSfCholesky,
      &kRaySampled,    &kBasisCreated};
  return v;
}

}  // namespace gleanmer::accel::ops
