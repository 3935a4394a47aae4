#pragma once
// Queries: Gaussian-mixture regression with the unexplored prior (docs/gmmap.md section 7).
//
//   occ(x) = (0.5 pi0 + sum_occ w_k(x)) / (pi0 + sum_all w_k(x))
//   var(x) = (pi0 (0.25 + sigma0^2) + sum_occ w_k(x)) / (pi0 + sum_all w_k(x)) - occ^2
//
// over the Gaussians whose (stored) 2-sigma box contains x, in R-tree search order, with
// w_k(x) = (W_k / det L_k) exp(-d^2/2) (no (2 pi)^{3/2}; RegressionGaussian in gaussian.h).
//
// A batch of B coordinates shares one R-tree search with the box enclosing them; each fetched
// Gaussian is evaluated for the batch's coordinates inside its box (time-interleaved in the
// chip). Because search order is a pure function of the tree and gating is per coordinate, a
// batch gives bit-identical results to B single queries.

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/errors.h"
#include "gleanmer/gmmap/gaussian.h"
#include "gleanmer/gmmap/gaussian_map.h"

namespace gleanmer::gmmap {

struct Occupancy {
  float occupancy = 0.5f;
  float variance = 0.0f;
};

template <ByteStorage S>
class Regressor {
 public:
  explicit Regressor(GaussianMap<S>& map)
      : map_(&map),
        pi0_(map.params().unexplored_evidence),
        prior_var_(map.params().unexplored_evidence * (0.25f + map.params().unexplored_variance)) {}

  QueryCounters& counters() { return qc_; }
  RTreeCounters& rtreeCounters() { return rc_; }
  void resetCounters() {
    qc_ = QueryCounters{};
    rc_ = RTreeCounters{};
  }

  // One coordinate (a batch of one).
  Occupancy query(const Vec3& x) {
    Occupancy o;
    queryBatch(std::span<const Vec3>(&x, 1), std::span<Occupancy>(&o, 1));
    return o;
  }

  // One batch: one R-tree search with the enclosing box. Throws InputError on a non-finite
  // coordinate.
  void queryBatch(std::span<const Vec3> xs, std::span<Occupancy> out) {
    const std::size_t n = xs.size();
    if (n == 0) return;
    Box3 box{xs[0], xs[0]};
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& x = xs[i];
      if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z))) {
        throw InputError("query coordinate " + std::to_string(i) + " of the batch is not finite");
      }
      box = boxUnion(box, Box3{x, x});
    }
    acc_.assign(n, Acc{0.5f * pi0_, prior_var_, pi0_});
    RTree<S>& tree = map_->tree();
    tree.setCounters(&rc_);
    RecordStore<S>& st = map_->store();
    qc_.batches += 1;
    qc_.coordinates += n;
    tree.search(box, [&](Handle h, const Box3& gbox) {
      const RegressionGaussian g(st.loadGaussian(h));
      qc_.gaussians_fetched += 1;
      qc_.gating_tests += n;
      for (std::size_t i = 0; i < n; ++i) {
        if (!boxContains(gbox, xs[i])) continue;
        const float w = g.weight(xs[i]);
        qc_.evaluations += 1;
        Acc& a = acc_[i];
        if (g.occupied) {
          a.occ += w;
          a.var += w;
          qc_.occupied_evaluations += 1;
        }
        a.total += w;
      }
    });
    for (std::size_t i = 0; i < n; ++i) {
      const Acc& a = acc_[i];
      const float occ = a.occ / a.total;
      out[i].occupancy = occ;
      out[i].variance = a.var / a.total - occ * occ;
    }
  }

  // Many coordinates in consecutive batches of `batch` (1 = one coordinate at a time).
  void queryAll(std::span<const Vec3> xs, int batch, std::span<Occupancy> out) {
    const std::size_t b = batch < 1 ? 1 : static_cast<std::size_t>(batch);
    for (std::size_t i = 0; i < xs.size(); i += b) {
      const std::size_t m = std::min(b, xs.size() - i);
      queryBatch(xs.subspan(i, m), out.subspan(i, m));
    }
  }

 private:
  struct Acc {
    float occ;
    float var;
    float total;
  };
  GaussianMap<S>* map_;
  float pi0_;
  float prior_var_;
  QueryCounters qc_;
  RTreeCounters rc_;
  std::vector<Acc> acc_;
};

}  // namespace gleanmer::gmmap
