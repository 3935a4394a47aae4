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

  SfCostParams sf{.row_overhead_cycles = 2,
                  .segment_read_cycles = 3,
                  .overlap_test_cycles = 5,
                  .merge_test_cycles = 7,
                  .onplane_test_cycles = 11,
                  .merge_cycles = 13,
                  .cluster_cycles = 17,
                  .gaussian_cycles = 19,
                  .cholesky_retry_cycles = 23};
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

  FgbgCostParams fgbg{.basis_cycles = 3, .ray_cycles = 2};

  FusionCostParams fusion{.slab_moment_cycles = 2,
                          .box_test_cycles = 3,
                          .candidate_cycles = 5,
                          .point_evaluation_cycles = 7,
                          .unscented_overhead_cycles = 11,
                          .closed_form_cycles = 13,
                          .eigen_cycles = 17,
                          .cholesky_cycles = 19,
                          .transform_cycles = 23,
                          .moment_match_cycles = 29,
                          .gaussian_cycles = 31};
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
  EXPECT_EQ(sfRowCycles(sf, segments, gaussians), 2u + 1u * 3u + 2u * 5u + 3u * 7u +
                                                      (4u + 5u) * 11u + 6u * 13u + (7u + 8u) * 17u +
                                                      9u * 19u + 10u * 23u);
  EXPECT_EQ(sfRowCycles(sf, {}, {}), 2u);  // an empty row still costs its overhead
}

TEST_F(CostModel, FgbgIsPerBasisAndPerRay) {
  EXPECT_EQ(fgbgCycles(fgbg, 10, 70), 30u + 140u);
  EXPECT_EQ(fgbgCycles(fgbg, 10, 0), 30u);  // segments method: no rays sampled
}

TEST_F(CostModel, FreeSpaceAndFusionMath) {
  const std::uint64_t hell = 54u * 7u + 11u + 2u * 13u + 3u * 17u;
  const std::uint64_t chol = (6u + 10u) * 19u;
  EXPECT_EQ(freeSpaceCycles(fusion, free_space, hellinger, gaussians),
            2u + 2u * 3u + 3u * 5u + hell + (4u + 5u) * 31u + chol);
  EXPECT_EQ(fusionCycles(fusion, free_pass, occupied_pass, hellinger, gaussians),
            8u * 23u + 5u * 29u + hell + chol);
}
