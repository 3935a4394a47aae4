#pragma once
// The accelerator's cost models, kernel-free: cycles of an engine for one unit of work (a row, a
// batch of clusters, a frame's fusion, a query batch), as functions of the golden model's
// counters for that unit of work (gleanmer/gmmap/counters.h). No SystemC, no kernel calls: the
// engines run the kernels, take the counters the call produced and ask these functions how long
// the hardware needed. Memory access cycles are not in here: they come from the Gaussian cache's
// cycle accumulator (the cache model returns each access's latency).
//
// Every parameter is a config key (each struct's fields(), nested as accel.* by
// AcceleratorConfig::fields()) with its default, unit and provenance. The construction engines
// SF, FGBG and fusion are described structurally (arithmetic_units.h, construction_operations.h):
// unit counts, latencies and initiation intervals, from which both cycles and area follow.
// docs/accelerator.md explains each formula.
#include <cstdint>

#include "gleanmer/accel/arithmetic_units.h"
#include "gleanmer/config/fields.h"
#include "gleanmer/gmmap/counters.h"

namespace gleanmer::accel {

using gmmap::Count;

// SS unit: `pixels_per_cycle` replicated pixel pipelines (the area table copies the SS datapath
// as many times); the exact slope needs a 4-cycle feedback per pixel, which the chip hides by
// interleaving `interleave_rows` rows (4 = exact, 1 = approximation).
struct SsCostParams {
  std::uint32_t pixels_per_cycle = 1;    // design: 1 pixel/cycle
  std::uint32_t interleave_rows = 1;     // 4 for the exact slope (design), 1 for the approximation
  std::uint64_t row_overhead_cycles = 4; // pipeline fill/drain per row (the 4-stage slope)
  std::uint64_t segment_out_cycles = 1;  // one segment record into the SF buffer per cycle

  // pixels_per_cycle, row_overhead_cycles, segment_out_cycles (interleave_rows follows
  // accel.ss.slope and accel.ss.exact_interleave_rows).
  static const config::Fields<SsCostParams>& fields();
};
// Cycles to segment `rows` rows of `pixels_per_row` pixels that emitted `segments` segments in
// total, processed as one interleave group (rows <= interleave_rows).
std::uint64_t ssGroupCycles(const SsCostParams& p, std::uint32_t rows, std::uint32_t pixels_per_row,
                            Count segments);

// SF unit: its own pool of shared fp units (arithmetic_units.h) for the segment x cluster tests,
// merges and occupied Gaussians (construction_operations.h), plus control: the row start and
// completion scan, one segment record read, one cluster record created or retired.
struct SfCostParams {
  std::uint64_t row_overhead_cycles = 2;  // row start, completion scan
  std::uint64_t segment_read_cycles = 1;  // one segment record from the line-segment buffer
  std::uint64_t cluster_cycles = 1;       // new / completed cluster record
  ArithmeticUnits units{{{{4, 1, 1}, {4, 1, 1}, {1, 4, 1}, {1, 4, 1}, {0, 4, 1}, {2, 1, 1}}}};

  static const config::Fields<SfCostParams>& fields();
};
std::uint64_t sfRowCycles(const SfCostParams& p, const gmmap::SegmentFusionCounters& sf,
                          const gmmap::GaussianCounters& created);

// FGBG unit: a free basis per occupied Gaussian, from its cluster's pixel-ray sums (segments
// method: a copy of the sums) or from K representative rays of the Gaussian (gaussians method,
// on FGBG's pool of shared fp units).
struct FgbgCostParams {
  std::uint64_t basis_cycles = 2;  // basis record written (both methods)
  ArithmeticUnits units{{{{4, 1, 1}, {4, 1, 1}, {1, 4, 1}, {1, 4, 1}, {0, 4, 1}, {1, 1, 1}}}};

  static const config::Fields<FgbgCostParams>& fields();
};
std::uint64_t fgbgCycles(const FgbgCostParams& p, Count bases, Count rays_sampled);

// Fusion engine: one pool of shared fp units (adders, multipliers, dividers, square-root, exp,
// comparators) runs every operation of free space and fusion (construction_operations.h); an
// operation's cycles are its resource bound on the pool or its critical path
// (arithmetic_units.h).
struct FusionCostParams {
  ArithmeticUnits units{{{{8, 1, 1}, {8, 1, 1}, {2, 4, 1}, {2, 4, 1}, {1, 4, 1}, {4, 1, 1}}}};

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
