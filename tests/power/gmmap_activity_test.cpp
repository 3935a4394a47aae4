// The mapping from the golden model's counters to the activity vocabulary.
#include "chip_architecture.h"
#include "gleanmer/power/gmmap_activity.h"

#include <gtest/gtest.h>

#include "gleanmer/gmmap/host.h"
#include "gleanmer/power/energy_model.h"
#include "gleanmer/scenarios/source_options.h"

namespace gleanmer::power {
namespace {

gmmap::FrameCounters sampleCounters() {
  gmmap::FrameCounters c;
  c.frames = 2;
  c.decode.pixels = 1000;
  c.decode.valid_pixels = 900;
  c.ss.points = 900;
  c.ss.accepts = 850;
  c.ss.stage2_tests = 700;
  c.ss.segments_emitted = 40;
  c.ss.basis_updates = 850;
  c.sf.segments_in = 40;
  c.sf.merges = 25;
  c.sf.new_clusters = 15;
  c.sf.clusters_completed = 15;
  c.gaussians.occupied_created = 6;
  c.gaussians.cholesky = 20;
  c.gaussians.regularization_steps = 2;
  c.free_space.rays_sampled = 42;
  c.free_space.bases = 6;
  c.hellinger.point_evaluations = 540;
  c.rtree_global.search_node_visits = 30;
  c.rtree_global.insert_node_visits = 5;
  c.rtree_local.node_writes = 4;
  c.storage.bytes_read = 800;
  c.storage.bytes_written = 81;
  c.storage.gaussian_loads = 10;
  return c;
}

TEST(GmmapActivity, CountersMapOntoTheVocabulary) {
  const Architecture g = chipArchitecture();
  const Activity a = constructionActivity(sampleCounters(), g);
  EXPECT_EQ(a.domain(), "construction");
  EXPECT_EQ(a.count(vocab::kDepthDecoderPixelDecoded), 1000u);
  EXPECT_EQ(a.count(vocab::kIoDepthWordIn), 1000u);
  EXPECT_EQ(a.count(vocab::kIoPoseIn), 2u);
  EXPECT_EQ(a.count(vocab::kSsAccept), 850u);
  EXPECT_EQ(a.count(vocab::kSfCholesky), 6u);
  EXPECT_EQ(a.count(vocab::kFusionCholesky), 16u);  // 20 + 2 retries - 6 in SF
  EXPECT_EQ(a.count(vocab::kFgbgRaySampled), 42u);
  EXPECT_EQ(a.count(vocab::kFgbgPixelBasisUpdate), 0u);
  EXPECT_EQ(a.count(vocab::kFusionPointEvaluation), 540u);
  EXPECT_EQ(a.count(vocab::kRtreeNodeVisit), 35u);
  EXPECT_EQ(a.count(vocab::kGlbReadBeat), 100u);  // 800 B / 8 B beats
  EXPECT_EQ(a.count(vocab::kGlbWriteBeat), 11u);  // rounded up
  EXPECT_EQ(a.count(vocab::kInterconnectBurst), 10u);
  EXPECT_EQ(a.count(vocab::kFusionLocalNodeWriteWord),
            4u * static_cast<Count>(g.quantity("node_record_words")));
  Architecture seg = g;
  seg.fgbg_method = FgbgMethod::kSegments;
  const Activity s = constructionActivity(sampleCounters(), seg);
  EXPECT_EQ(s.count(vocab::kFgbgPixelBasisUpdate), 850u);
  EXPECT_EQ(s.count(vocab::kFgbgBasisMerge), 25u);
  EXPECT_EQ(s.count(vocab::kFgbgRaySampled), 0u);
  // Every name exists in the tables.
  EXPECT_NO_THROW(evaluateEnergy(a, loadEnergyTable(defaultCornerFile("construction"), g)));
  EXPECT_NO_THROW(evaluateEnergy(s, loadEnergyTable(defaultCornerFile("construction"), seg)));
}

TEST(GmmapActivity, QueriesMapOntoTheVocabulary) {
  gmmap::QueryCounters q;
  q.coordinates = 32;
  q.batches = 2;
  q.gaussians_fetched = 10;
  q.gating_tests = 160;
  q.evaluations = 50;
  gmmap::RTreeCounters t;
  t.search_node_visits = 6;
  gmmap::StorageCounters s;
  s.bytes_read = 64;
  const Activity a = queryActivity(q, t, s, chipArchitecture());
  EXPECT_EQ(a.domain(), "query");
  EXPECT_EQ(a.count(vocab::kRegressionEvaluation), 50u);
  EXPECT_EQ(a.count(vocab::kRegressionCoordinateBoxed), 32u);
  EXPECT_EQ(a.count(vocab::kRegressionBatchStarted), 2u);
  EXPECT_EQ(a.count(vocab::kGlbReadBeat), 8u);
  q.batches = 32;  // single queries: no batch box
  EXPECT_EQ(
      queryActivity(q, t, s, chipArchitecture()).count(vocab::kRegressionCoordinateBoxed),
      0u);
  EXPECT_NO_THROW(
      evaluateEnergy(a, loadEnergyTable(defaultCornerFile("query"), chipArchitecture())));
}

// Two frames of the room scenario through the golden model: the mapped activity has work in
// every construction engine, and free bases from segments cost more in the FGBG unit.
TEST(GmmapActivity, GoldenModelFramesGiveEnergyInEveryEngine) {
  scenarios::SourceOptions so;
  so.scenario = "room";
  so.frames = 2;
  auto energyOf = [&](FgbgMethod m) {
    auto src = scenarios::openSource(so);
    gmmap::GmmapParams p = src->params();
    p.free_bases = m == FgbgMethod::kSegments ? gmmap::FreeBasesMethod::kPixelRays
                                              : gmmap::FreeBasesMethod::kOccupiedGaussians;
    gmmap::HostByteStorage storage(4u << 20);
    gmmap::HostMap map(storage, src->intrinsics(), p);
    gmmap::HostMapBuilder builder(map);
    for (int i = 0; i < src->frameCount(); ++i) {
      const scenarios::Frame f = src->frame(i);
      builder.integrate(f.depth, f.pose);
    }
    Architecture arch = chipArchitecture();
    arch.fgbg_method = m;
    return evaluateEnergy(constructionActivity(builder.totals(), arch),
                          loadEnergyTable(defaultCornerFile("construction"), arch));
  };
  const EnergyBreakdown g = energyOf(FgbgMethod::kGaussians);
  const EnergyBreakdown s = energyOf(FgbgMethod::kSegments);
  for (const char* c : {"depth_decoder", "ss", "sf", "fgbg", "fusion", "rtree", "glb"}) {
    EXPECT_GT(g.components.at(c).dynamic_pj, 0) << c;
  }
  EXPECT_GT(s.components.at("fgbg").dynamic_pj, g.components.at("fgbg").dynamic_pj);
}

}  // namespace
}  // namespace gleanmer::power
