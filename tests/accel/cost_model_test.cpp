// The accelerator's cost models (models/accel/cost_model.h): kernel-free arithmetic over the
// golden model's counters. Each formula is checked against a hand computation with distinct
// parameter values, so a term that is dropped, doubled or weighted by the wrong parameter fails.
#include "gleanmer/accel/cost_model.h"

#include <gtest/gtest.h>

using namespace gleanmer;
using namespace gleanmer::accel;

namespace {

// The inputs of every formula, set once (each test may change some for a second case): each
// cost parameter a distinct value within its engine. The Gaussian counters are shared by SF and
// the fusion engine, and each formula must charge only its own fields of them (SF the occupied
// Gaussians and their regularised retries; free space and fusion the free Gaussians, Choleskys,
// retries and transforms): the other engine's non-zero fields test that too.
class CostModel : public ::testing::Test {
 protected:
  SsCostParams ss{.pixels_per_cycle = 1, .row_overhead_cycles = 4, .segment_out_cycles = 3};

  // SF, FGBG and fusion: the default unit pools (construction_cost_test.cpp checks the unit
  // arithmetic itself).
  SfCostParams sf{.row_overhead_cycles = 2, .segment_read_cycles = 3, .cluster_cycles = 17};
  gmmap::SegmentFusionCounters segments{.segments_in = 1,
                                        .overlap_tests = 2,
                                        .merge_tests = 3,
                                        .onplane_single = 4,
                                        .onplane_plane = 5,
                                        .merges = 6,
                                        .new_clusters = 7,
                                        .clusters_completed = 8};
  gmmap::GaussianCounters gaussians{.occupied_created = 9,
                                    .free_created = 4,
                                    .free_pruned_weight = 5,
                                    .cholesky = 6,
                                    .regularization_steps = 10,
                                    .transformed = 8};

  FgbgCostParams fgbg{.basis_cycles = 3};

  FusionCostParams fusion;
  gmmap::FreeSpaceCounters free_space{.slab_moments = 1, .box_tests = 2, .candidates = 3};
  gmmap::HellingerCounters hellinger{.unscented_tests = 1,
                                     .point_evaluations = 54,
                                     .closed_form_tests = 2,
                                     .eigen_decompositions = 3};
  gmmap::FusionCounters free_pass{.moment_matches = 2};
  gmmap::FusionCounters occupied_pass{.moment_matches = 3};
};

}  // namespace

TEST_F(CostModel, SsGroupIsPixelsOfEveryRowPlusOneOverheadPlusSegments) {
  // The approximation: one row of 640 pixels with 10 segments.
  EXPECT_EQ(ssGroupCycles(ss, 1, 640, 10), 640u + 4u + 30u);
  // The exact slope's 4-row interleave: 4 rows share the pipeline and one fill/drain.
  EXPECT_EQ(ssGroupCycles(ss, 4, 640, 10), 4u * 640u + 4u + 30u);
  // Two pixels per cycle, odd width: rounded up per row.
  ss.pixels_per_cycle = 2;
  EXPECT_EQ(ssGroupCycles(ss, 2, 641, 0), 2u * 321u + 4u);
  EXPECT_EQ(ssGroupCycles(ss, 0, 640, 5), 0u);
}

TEST_F(CostModel, SfRowChargesEveryTest) {
  // Default SF pool: 4 adders, 4 multipliers, 1 divider, 1 sqrt, 2 comparators; add/mul/cmp
  // latency 1, div/sqrt 4, all pipelined. Streamed: n x resource + (path - resource) once;
  // chained: n x max(resource, path).
  const std::uint64_t overlap = 2u * 1u + (4u + 1u - 1u);  // div-bound 1, path 5
  const std::uint64_t parallel = 3u * 6u;                  // resource 2, path 2 + 3 + 1
  const std::uint64_t single = 4u * 8u;                    // resource 2, path 1 + 2 + 4 + 1
  const std::uint64_t plane = 5u * 13u;                    // resource 5, path 4 + 4 + 4 + 1
  const std::uint64_t merge = 6u * 6u;                     // resource ceil(21 / 4), path 3
  const std::uint64_t created = 9u * 6u + (14u - 6u);      // resource 6 (mul), path 14
  const std::uint64_t chol = 16u * 6u + (29u - 6u);        // resource 6 (div), path 29
  EXPECT_EQ(sfRowCycles(sf, segments, gaussians), 2u + 1u * 3u + (7u + 8u) * 17u + overlap +
                                                      parallel + single + plane + merge + created +
                                                      chol);
  EXPECT_EQ(sfRowCycles(sf, {}, {}), 2u);  // an empty row still costs its overhead
}

TEST_F(CostModel, FgbgIsPerBasisAndPerRay) {
  // basis_created: resource 4 compares / 1 comparator = 4, path 3; ray_sampled: 39 mul / 4 = 10,
  // path 4 + 5 + 4 + 4 + 1 = 18.
  EXPECT_EQ(fgbgCycles(fgbg, 10, 70), 10u * 3u + 10u * 4u + 70u * 10u + (18u - 10u));
  EXPECT_EQ(fgbgCycles(fgbg, 10, 0), 10u * 3u + 10u * 4u);  // segments method: no rays sampled
}

TEST_F(CostModel, FreeSpaceAndFusionMath) {
  // Default fusion pool: 8 adders, 8 multipliers, 2 dividers, 2 sqrt, 1 exp, 4 comparators;
  // add/mul/cmp latency 1, div/sqrt/exp 4. Unscented: 54 evaluations (resource 2, path 16),
  // the test (resource 4, path 9 + 11 + 8 + 4 + 4 + 2 = 38); 2 closed-form tests (resource 5,
  // path 9 + 9 + 16 + 16 + 4 + 1 = 55); 3 eigen-decompositions (resource 33, path
  // 37 + 38 + 40 + 72 = 187).
  const std::uint64_t hell = (54u * 2u + 14u) + 38u + 2u * 55u + 3u * 187u;
  // 16 Choleskys, chained: path 3 + 2 + 12 + 12 = 29.
  const std::uint64_t chol = 16u * 29u;
  // Slab moment: resource 4 (mul), path 3 + 4 + 4 + 4 = 15; box test: 2 cycles each (6 / 4),
  // path 1; candidate: resource 4 (add), path 3 + 3 + 4 + 4 + 1 = 15; free Gaussian: resource
  // 2, path 1 + 2 + 4 + 1 = 8.
  EXPECT_EQ(freeSpaceCycles(fusion, free_space, hellinger, gaussians),
            (4u + 11u) + 2u * 2u + (3u * 4u + 11u) + hell + (9u * 2u + 6u) + chol);
  // Transform: 8 x resource 8 (mul) + (path 5 + 3 + 4 - 8) once; moment match chained: resource
  // 9 (mul), path 4 + 6 + 4 + 4 = 18.
  EXPECT_EQ(fusionCycles(fusion, free_pass, occupied_pass, hellinger, gaussians),
            (8u * 8u + 4u) + 5u * 18u + hell + chol);
}
