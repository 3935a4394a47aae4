#include "gleanmer/accel/cost_model.h"

#include "gleanmer/accel/construction_operations.h"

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
  const ArithmeticUnits& u = p.units;
  return p.row_overhead_cycles + sf.segments_in * p.segment_read_cycles +
         (sf.new_clusters + sf.clusters_completed) * p.cluster_cycles +
         operationCycles(u, ops::kOverlapTest, sf.overlap_tests) +
         operationCycles(u, ops::kParallelTest, sf.merge_tests) +
         operationCycles(u, ops::kOnplaneSingle, sf.onplane_single) +
         operationCycles(u, ops::kOnplanePlane, sf.onplane_plane) +
         operationCycles(u, ops::kMerge, sf.merges) +
         operationCycles(u, ops::kOccupiedGaussian, created.occupied_created) +
         operationCycles(u, ops::kSfCholesky, created.cholesky + created.regularization_steps);
}

std::uint64_t fgbgCycles(const FgbgCostParams& p, Count bases, Count rays_sampled) {
  return bases * p.basis_cycles + operationCycles(p.units, ops::kBasisCreated, bases) +
         operationCycles(p.units, ops::kRaySampled, rays_sampled);
}

namespace {

// The Hellinger tests of either stage: their sigma points and point evaluations stream through
// the pool, each test then waits for its last point.
std::uint64_t hellingerCycles(const ArithmeticUnits& u, const gmmap::HellingerCounters& h) {
  return operationCycles(u, ops::kSigmaPoint, h.sigma_points) +
         operationCycles(u, ops::kPointEvaluation, h.point_evaluations) +
         operationCycles(u, ops::kUnscentedTest, h.unscented_tests) +
         operationCycles(u, ops::kClosedFormTest, h.closed_form_tests) +
         operationCycles(u, ops::kEigenDecomposition, h.eigen_decompositions);
}

std::uint64_t choleskyCycles(const ArithmeticUnits& u, const gmmap::GaussianCounters& g) {
  return operationCycles(u, ops::kFusionCholesky, g.cholesky + g.regularization_steps);
}

}  // namespace

std::uint64_t freeSpaceCycles(const FusionCostParams& p, const gmmap::FreeSpaceCounters& fs,
                              const gmmap::HellingerCounters& h, const gmmap::GaussianCounters& g) {
  const ArithmeticUnits& u = p.units;
  return operationCycles(u, ops::kSlabMoment, fs.slab_moments) +
         operationCycles(u, ops::kBoxTest, fs.box_tests) +
         operationCycles(u, ops::kCandidate, fs.candidates) + hellingerCycles(u, h) +
         operationCycles(u, ops::kFreeGaussian, g.free_created + g.free_pruned_weight) +
         choleskyCycles(u, g);
}

std::uint64_t fusionCycles(const FusionCostParams& p, const gmmap::FusionCounters& free_pass,
                           const gmmap::FusionCounters& occupied_pass,
                           const gmmap::HellingerCounters& h, const gmmap::GaussianCounters& g) {
  const ArithmeticUnits& u = p.units;
  return operationCycles(u, ops::kTransform, g.transformed) +
         operationCycles(u, ops::kMomentMatch,
                         free_pass.moment_matches + occupied_pass.moment_matches) +
         hellingerCycles(u, h) + choleskyCycles(u, g);
}

namespace {

// A cycle count of a cost model: 0..1e6 cycles.
template <class P>
config::Field<P> cycles(const char* key, std::uint64_t P::*member, const char* doc) {
  return config::number<P>(key, member, "cycles", 0, 1e6, doc);
}

}  // namespace

const config::Fields<SsCostParams>& SsCostParams::fields() {
  using P = SsCostParams;
  static const config::Fields<P> f = {
      config::number<P>("pixels_per_cycle", &P::pixels_per_cycle, "pixels/cycle", 1, 64,
                        "replicated SS pixel pipelines (design: 1); the area table copies the SS "
                        "datapath as many times")
          .plausible(1, 4, "the depth stream delivers up to a few pixels per cycle; each copy "
                           "costs a whole SS datapath"),
      cycles("row_overhead_cycles", &P::row_overhead_cycles,
             "pipeline fill/drain per row (interleave group)")
          .plausible(1, 8, "the 4-stage slope pipeline, plus up to a few cycles of row set-up"),
      cycles("segment_out_cycles", &P::segment_out_cycles,
             "per segment written to the SF line-segment buffer")
          .plausible(1, 12, "one record per cycle on a wide port to one 64-bit word per cycle "
                            "(12 words of a record)"),
  };
  return f;
}

const config::Fields<SfCostParams>& SfCostParams::fields() {
  using P = SfCostParams;
  static const config::Fields<P> f = config::join<P>({
      {
          cycles("row_overhead_cycles", &P::row_overhead_cycles,
                 "per row: row start and the completion scan")
              .plausible(1, 8, "a few control cycles per row"),
          cycles("segment_read_cycles", &P::segment_read_cycles,
                 "per segment read from the line-segment buffer")
              .plausible(1, 12, "one record per cycle to one 64-bit word per cycle"),
          cycles("cluster_cycles", &P::cluster_cycles, "per new or completed cluster record")
              .plausible(1, 15, "one record per cycle to one 64-bit word per cycle (15 words)"),
      },
      arithmeticUnitFields<P>(&P::units,
                              {UnitKind::kAdd, UnitKind::kMul, UnitKind::kDiv, UnitKind::kSqrt,
                               UnitKind::kCmp},
                              "SF engine"),
  });
  return f;
}

const config::Fields<FgbgCostParams>& FgbgCostParams::fields() {
  using P = FgbgCostParams;
  static const config::Fields<P> f = config::join<P>({
      {
          cycles("basis_cycles", &P::basis_cycles, "per basis record written")
              .plausible(1, 11, "one record per cycle to one 64-bit word per cycle (11 words)"),
      },
      arithmeticUnitFields<P>(&P::units,
                              {UnitKind::kAdd, UnitKind::kMul, UnitKind::kDiv, UnitKind::kSqrt,
                               UnitKind::kCmp},
                              "FGBG engine"),
  });
  return f;
}

const config::Fields<FusionCostParams>& FusionCostParams::fields() {
  using P = FusionCostParams;
  static const config::Fields<P> f = arithmeticUnitFields<P>(
      &P::units,
      {UnitKind::kAdd, UnitKind::kMul, UnitKind::kDiv, UnitKind::kSqrt, UnitKind::kExp,
       UnitKind::kCmp},
      "fusion engine");
  return f;
}

}  // namespace gleanmer::accel
