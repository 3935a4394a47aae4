#pragma once
// The accelerator's cost models, kernel-free: cycles of an engine for one unit of work (a row, a
// batch of clusters, a frame's fusion, a query batch), as functions of the golden model's
// counters for that unit of work (gleanmer/gmmap/counters.h). No SystemC, no kernel calls: the
// engines run the kernels, take the counters the call produced and ask these functions how long
// the hardware needed. Memory access cycles are not in here: they come from the Gaussian cache's
// cycle accumulator (the cache model returns each access's latency).
//
// Every parameter is a config key (each struct's fields(), nested as accel.* by
// AcceleratorConfig::fields()) with its default, unit and provenance: "design" (section 4 table of
// the design), "paper" (the Gleanmer paper) or "first cut" (a plausible datapath figure, to
// validate against RTL or the paper's budgets).
// docs/accelerator.md explains each formula.
#include <cstdint>

#include "gleanmer/config/fields.h"
#include "gleanmer/gmmap/counters.h"

namespace gleanmer::accel {

using gmmap::Count;

// SS unit: 1 pixel per cycle (design); the exact slope needs a 4-cycle feedback per pixel, which
// the chip hides by interleaving `interleave_rows` rows (4 = exact, 1 = approximation).
struct SsCostParams {
  std::uint32_t pixels_per_cycle = 1;    // design: 1 pixel/cycle
  std::uint32_t interleave_rows = 1;     // 4 for the exact slope (design), 1 for the approximation
  std::uint64_t row_overhead_cycles = 4; // first cut: pipeline fill/drain per row (the 4-stage slope)
  std::uint64_t segment_out_cycles = 1;  // first cut: one segment written to the SF buffer per cycle

  // pixels_per_cycle, row_overhead_cycles, segment_out_cycles (interleave_rows follows
  // accel.ss.slope and accel.ss.exact_interleave_rows).
  static const config::Fields<SsCostParams>& fields();
};
// Cycles to segment `rows` rows of `pixels_per_row` pixels that emitted `segments` segments in
// total, processed as one interleave group (rows <= interleave_rows).
std::uint64_t ssGroupCycles(const SsCostParams& p, std::uint32_t rows, std::uint32_t pixels_per_row,
                            Count segments);

// SF unit: every segment is compared with the incomplete clusters (design: cycles per segment
// proportional to the incomplete clusters compared).
struct SfCostParams {
  std::uint64_t row_overhead_cycles = 2;  // first cut: row start, completion scan
  std::uint64_t segment_read_cycles = 1;  // first cut
  std::uint64_t overlap_test_cycles = 1;  // first cut: one segment x cluster overlap per cycle
  std::uint64_t merge_test_cycles = 2;    // first cut: plane length + parallel test
  std::uint64_t onplane_test_cycles = 3;  // first cut: on-plane test (cross product, 3 muls deep)
  std::uint64_t merge_cycles = 2;         // first cut: sums update
  std::uint64_t cluster_cycles = 1;       // first cut: new / completed cluster bookkeeping
  std::uint64_t gaussian_cycles = 12;     // first cut: mean/covariance from the sums + Cholesky
  std::uint64_t cholesky_retry_cycles = 8;  // first cut: one regularised retry

  static const config::Fields<SfCostParams>& fields();
};
std::uint64_t sfRowCycles(const SfCostParams& p, const gmmap::SegmentFusionCounters& sf,
                          const gmmap::GaussianCounters& created);

// FGBG unit: a free basis per occupied Gaussian, from its cluster's pixel-ray sums (segments
// method: a copy of the sums) or from K representative rays of the Gaussian (gaussians method).
struct FgbgCostParams {
  std::uint64_t basis_cycles = 2;  // first cut: basis record written (both methods)
  std::uint64_t ray_cycles = 1;    // first cut: one representative ray per cycle (pipelined)

  static const config::Fields<FgbgCostParams>& fields();
};
std::uint64_t fgbgCycles(const FgbgCostParams& p, Count bases, Count rays_sampled);

// Fusion engine: pipelined math units (design: cycles per test and per merge). The unscented
// Hellinger test evaluates 54 (sigma point, component) pdfs at one per `point_evaluation_cycles`.
struct FusionCostParams {
  std::uint64_t slab_moment_cycles = 2;         // first cut: closed-form slab moments of a basis
  std::uint64_t box_test_cycles = 1;            // first cut
  std::uint64_t candidate_cycles = 1;           // first cut: moment sums of a candidate
  std::uint64_t point_evaluation_cycles = 1;    // first cut: pipelined solve + exp, II = 1
  std::uint64_t unscented_overhead_cycles = 8;  // first cut: sigma points set-up, compare
  std::uint64_t closed_form_cycles = 24;        // first cut: determinants, log, exp
  std::uint64_t eigen_cycles = 40;              // first cut: 3x3 Jacobi sweeps
  std::uint64_t cholesky_cycles = 8;            // first cut: 3x3 Cholesky (3 sqrt, 3 div)
  std::uint64_t transform_cycles = 6;           // first cut: R S R^T + t, pipelined
  std::uint64_t moment_match_cycles = 4;        // first cut: fused moments of two Gaussians
  std::uint64_t gaussian_cycles = 4;            // first cut: free Gaussian from slab moments

  static const config::Fields<FusionCostParams>& fields();
};
// The math of the free-space stage (slab moments, merging tests, free Gaussians).
std::uint64_t freeSpaceCycles(const FusionCostParams& p, const gmmap::FreeSpaceCounters& fs,
                              const gmmap::HellingerCounters& h, const gmmap::GaussianCounters& g);
// The math of local-to-global fusion (transforms, moment matching, Hellinger tests).
std::uint64_t fusionCycles(const FusionCostParams& p, const gmmap::FusionCounters& free_pass,
                           const gmmap::FusionCounters& occupied_pass,
                           const gmmap::HellingerCounters& h, const gmmap::GaussianCounters& g);

}  // namespace gleanmer::accel
