#include "gleanmer/accel/cost_model.h"

namespace gleanmer::accel {

namespace {

std::uint64_t ceilDiv(std::uint64_t a, std::uint64_t b) {
  return b == 0 ? a : (a + b - 1) / b;
}

}  // namespace

std::uint64_t ssGroupCycles(const SsCostParams& p, std::uint32_t rows, std::uint32_t pixels_per_row,
                            Count segments) {
  if (rows == 0) return 0;
  // The interleaved rows share the pipeline: one pixel of one of them per cycle, so a group of
  // r rows costs r rows of pixels; the fill/drain is paid once per group.
  return std::uint64_t{rows} * ceilDiv(pixels_per_row, p.pixels_per_cycle) +
         p.row_overhead_cycles + segments * p.segment_out_cycles;
}

std::uint64_t sfRowCycles(const SfCostParams& p, const gmmap::SegmentFusionCounters& sf,
                          const gmmap::GaussianCounters& created) {
  return p.row_overhead_cycles + sf.segments_in * p.segment_read_cycles +
         sf.overlap_tests * p.overlap_test_cycles + sf.merge_tests * p.merge_test_cycles +
         (sf.onplane_single + sf.onplane_plane) * p.onplane_test_cycles +
         sf.merges * p.merge_cycles + (sf.new_clusters + sf.clusters_completed) * p.cluster_cycles +
         created.occupied_created * p.gaussian_cycles +
         created.regularization_steps * p.cholesky_retry_cycles;
}

std::uint64_t fgbgCycles(const FgbgCostParams& p, Count bases, Count rays_sampled) {
  return bases * p.basis_cycles + rays_sampled * p.ray_cycles;
}

namespace {

std::uint64_t hellingerCycles(const FusionCostParams& p, const gmmap::HellingerCounters& h) {
  return h.point_evaluations * p.point_evaluation_cycles +
         h.unscented_tests * p.unscented_overhead_cycles +
         h.closed_form_tests * p.closed_form_cycles + h.eigen_decompositions * p.eigen_cycles;
}

std::uint64_t choleskyCycles(const FusionCostParams& p, const gmmap::GaussianCounters& g) {
  return (g.cholesky + g.regularization_steps) * p.cholesky_cycles;
}

}  // namespace

std::uint64_t freeSpaceCycles(const FusionCostParams& p, const gmmap::FreeSpaceCounters& fs,
                              const gmmap::HellingerCounters& h, const gmmap::GaussianCounters& g) {
  return fs.slab_moments * p.slab_moment_cycles + fs.box_tests * p.box_test_cycles +
         fs.candidates * p.candidate_cycles + hellingerCycles(p, h) +
         (g.free_created + g.free_pruned_weight) * p.gaussian_cycles + choleskyCycles(p, g);
}

std::uint64_t fusionCycles(const FusionCostParams& p, const gmmap::FusionCounters& free_pass,
                           const gmmap::FusionCounters& occupied_pass,
                           const gmmap::HellingerCounters& h, const gmmap::GaussianCounters& g) {
  return g.transformed * p.transform_cycles +
         (free_pass.moment_matches + occupied_pass.moment_matches) * p.moment_match_cycles +
         hellingerCycles(p, h) + choleskyCycles(p, g);
}

namespace {

// A "first cut" or design cycle count of a cost model: 0..1e6 cycles.
template <class P>
config::Field<P> cycles(const char* key, std::uint64_t P::*member, const char* doc) {
  return config::number<P>(key, member, "cycles", 0, 1e6, doc);
}

}  // namespace

const config::Fields<SsCostParams>& SsCostParams::fields() {
  using P = SsCostParams;
  static const config::Fields<P> f = {
      config::number<P>("pixels_per_cycle", &P::pixels_per_cycle, "pixels/cycle", 1, 64,
                        "design: 1 pixel/cycle"),
      cycles("row_overhead_cycles", &P::row_overhead_cycles,
             "first cut: pipeline fill/drain per row (interleave group)"),
      cycles("segment_out_cycles", &P::segment_out_cycles,
             "first cut: per segment written to the SF line-segment buffer"),
  };
  return f;
}

const config::Fields<SfCostParams>& SfCostParams::fields() {
  using P = SfCostParams;
  static const config::Fields<P> f = {
      cycles("row_overhead_cycles", &P::row_overhead_cycles, "first cut: per row"),
      cycles("segment_read_cycles", &P::segment_read_cycles, "first cut: per segment"),
      cycles("overlap_test_cycles", &P::overlap_test_cycles,
             "first cut: per segment x incomplete cluster overlap test"),
      cycles("merge_test_cycles", &P::merge_test_cycles, "first cut: plane length + parallel test"),
      cycles("onplane_test_cycles", &P::onplane_test_cycles, "first cut: on-plane test"),
      cycles("merge_cycles", &P::merge_cycles, "first cut: cluster sums update"),
      cycles("cluster_cycles", &P::cluster_cycles, "first cut: new or completed cluster"),
      cycles("gaussian_cycles", &P::gaussian_cycles,
             "first cut: occupied Gaussian from the sums (mean, covariance, Cholesky)"),
      cycles("cholesky_retry_cycles", &P::cholesky_retry_cycles,
             "first cut: per regularised Cholesky retry"),
  };
  return f;
}

const config::Fields<FgbgCostParams>& FgbgCostParams::fields() {
  using P = FgbgCostParams;
  static const config::Fields<P> f = {
      cycles("basis_cycles", &P::basis_cycles, "first cut: per basis"),
      cycles("ray_cycles", &P::ray_cycles, "first cut: per representative ray (gaussians method)"),
  };
  return f;
}

const config::Fields<FusionCostParams>& FusionCostParams::fields() {
  using P = FusionCostParams;
  static const config::Fields<P> f = {
      cycles("slab_moment_cycles", &P::slab_moment_cycles, "first cut: closed-form slab moments"),
      cycles("box_test_cycles", &P::box_test_cycles, "first cut"),
      cycles("candidate_cycles", &P::candidate_cycles, "first cut"),
      cycles("point_evaluation_cycles", &P::point_evaluation_cycles,
             "first cut: pipelined pdf evaluation (II 1), 54 per unscented test"),
      cycles("unscented_overhead_cycles", &P::unscented_overhead_cycles,
             "first cut: per unscented Hellinger test"),
      cycles("closed_form_cycles", &P::closed_form_cycles, "first cut: closed-form Hellinger test"),
      cycles("eigen_cycles", &P::eigen_cycles, "first cut: 3x3 eigen-decomposition"),
      cycles("cholesky_cycles", &P::cholesky_cycles, "first cut: 3x3 Cholesky"),
      cycles("transform_cycles", &P::transform_cycles, "first cut: camera -> world transform"),
      cycles("moment_match_cycles", &P::moment_match_cycles, "first cut: fused moments"),
      cycles("gaussian_cycles", &P::gaussian_cycles, "first cut: free Gaussian from slab moments"),
  };
  return f;
}

}  // namespace gleanmer::accel
