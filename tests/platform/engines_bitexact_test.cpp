// The accelerator engines are bit-exact with the golden model: for each
// scenario and option combination of the matrix, `gleanmer-vp run --scenario S --frames 3` (the
// built-in frame-loop firmware, the whole SoC) leaves in the global buffer, after the firmware's
// cache flush, exactly the bytes of the golden model's HostByteStorage built with the same
// options, and every query answer (occupancy and variance) equals the golden Regressor's bit for
// bit. Timing never changes results: other cache sizes, bus widths and CPU quanta give the same
// bytes and answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <string>
#include <tuple>

#include "gleanmer/gmmap/host.h"
#include "gleanmer/gmmap/query_workload.h"
#include "gleanmer/platform/config.h"
#include "gleanmer/platform/run_options.h"
#include "gleanmer/scenarios/explored_waypoints.h"
#include "gleanmer/scenarios/source_options.h"

using namespace gleanmer;
using namespace gleanmer::platform;

namespace {

struct Case {
  std::string scenario;
  gmmap::NumberFormat format;
  gmmap::FreeBasesMethod fgbg;
  int batch;
  gmmap::SlopeMode slope;
};

constexpr int kFrames = 3;
constexpr std::uint32_t kQueries = 600;

struct VpResult {
  int code = 0;
  std::vector<std::uint8_t> glb;
  std::vector<io::ResultBatch> results;
  RunSummary summary;
};

VpResult runVp(const Case& c, const std::vector<std::string>& extra = {}) {
  Config config;
  config.set(std::string("accel.number_format=") + gmmap::toString(c.format));
  config.set(std::string("accel.fgbg.method=") +
             (c.fgbg == gmmap::FreeBasesMethod::kPixelRays ? "segments" : "gaussians"));
  config.set(std::string("accel.ss.slope=") + gmmap::toString(c.slope));
  config.set("accel.regression.batch=" + std::to_string(c.batch));
  config.set("query.coordinates=" + std::to_string(kQueries));
  config.set("firmware.report_every=0");
  for (const std::string& s : extra)
    config.set(s);
  RunOptions o;
  scenarios::SourceOptions so;
  so.scenario = c.scenario;
  so.frames = kFrames;
  o.source = so;
  VpResult r;
  o.after_end = [&r](Soc& soc) {
    const bus::GlobalBuffer& g = soc.globalBuffer();
    r.glb.assign(g.data(), g.data() + g.size());
    r.results = soc.hostLink().results();
  };
  r.code = run(config, o, &r.summary);
  return r;
}

struct Golden {
  std::vector<std::uint8_t> bytes;
  std::vector<gmmap::Occupancy> answers;
  std::uint64_t occupied = 0, free = 0;
};

Golden runGolden(const Case& c) {
  scenarios::SourceOptions so;
  so.scenario = c.scenario;
  so.frames = kFrames;
  const auto src = scenarios::openSource(so);
  gmmap::GmmapParams p = src->params();
  p.number_format = c.format;
  p.free_bases = c.fgbg;
  p.slope = c.slope;
  gmmap::HostByteStorage storage;
  gmmap::HostMap map(storage, src->intrinsics(), p);
  gmmap::HostMapBuilder builder(map);
  for (int f = 0; f < src->frameCount(); ++f) {
    const scenarios::Frame frame = src->frame(f);
    builder.integrate(frame.depth, frame.pose);
  }
  Golden g;
  g.bytes = storage.bytes();
  g.occupied = map.occupiedCount();
  g.free = map.freeCount();
  gmmap::Box3 region;
  EXPECT_TRUE(map.bounds(region));
  // The VP's default query workload (query.mode explored, decision 0024): paths between 512
  // waypoints on observed rays of the source, seed 1, 0.1 m steps.
  const std::vector<gmmap::Vec3> waypoints = scenarios::sampleExploredWaypoints(*src, 512, 1);
  const std::vector<gmmap::Vec3> xs = gmmap::trajectoryQueries(waypoints, kQueries, {1, 0.1f});
  g.answers.resize(xs.size());
  gmmap::HostRegressor reg(map);
  reg.queryAll(xs, c.batch, g.answers);
  return g;
}

void expectSame(const Golden& g, const VpResult& vp, const std::string& what) {
  ASSERT_EQ(vp.code, 0) << what << ": " << vp.summary.message;
  ASSERT_GE(vp.glb.size(), g.bytes.size());
  std::size_t first_diff = g.bytes.size();
  for (std::size_t i = 0; i < g.bytes.size(); ++i) {
    if (g.bytes[i] != vp.glb[i]) {
      first_diff = i;
      break;
    }
  }
  EXPECT_EQ(first_diff, g.bytes.size()) << what << ": global buffer differs from the golden bytes";
  EXPECT_EQ(vp.summary.accel.occupied, g.occupied) << what;
  EXPECT_EQ(vp.summary.accel.free, g.free) << what;
  // Answers in stream order.
  std::vector<float> occ, var;
  for (const io::ResultBatch& b : vp.results) {
    occ.insert(occ.end(), b.occupancy.begin(), b.occupancy.end());
    var.insert(var.end(), b.variance.begin(), b.variance.end());
  }
  ASSERT_EQ(occ.size(), g.answers.size()) << what;
  ASSERT_EQ(var.size(), g.answers.size()) << what;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < occ.size(); ++i) {
    if (std::bit_cast<std::uint32_t>(occ[i]) !=
            std::bit_cast<std::uint32_t>(g.answers[i].occupancy) ||
        std::bit_cast<std::uint32_t>(var[i]) != std::bit_cast<std::uint32_t>(g.answers[i].variance))
      bad++;
  }
  EXPECT_EQ(bad, 0u) << what << ": query answers differ";
}

class EnginesBitExact : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(EnginesBitExact, GlobalBufferAndAnswersEqualTheGoldenModel) {
  const Case& c = GetParam();
  const Golden g = runGolden(c);
  ASSERT_GT(g.occupied, 0u);
  expectSame(g, runVp(c), c.scenario);
}

namespace {
std::vector<Case> matrix() {
  std::vector<Case> out;
  for (const char* s : {"room", "city", "forest"}) {
    for (gmmap::NumberFormat f : {gmmap::NumberFormat::kFloat32, gmmap::NumberFormat::kFloat19}) {
      for (gmmap::FreeBasesMethod m :
           {gmmap::FreeBasesMethod::kPixelRays, gmmap::FreeBasesMethod::kOccupiedGaussians}) {
        for (int b : {1, 16}) {
          // Both slope modes are covered: exact with batch 1, the approximation with batch 16.
          out.push_back(
              {s, f, m, b, b == 1 ? gmmap::SlopeMode::kExact : gmmap::SlopeMode::kApproximate});
        }
      }
    }
  }
  return out;
}
std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  return c.scenario + "_" + gmmap::toString(c.format) + "_" +
         (c.fgbg == gmmap::FreeBasesMethod::kPixelRays ? "segments" : "gaussians") + "_batch" +
         std::to_string(c.batch) + "_" + gmmap::toString(c.slope);
}
}  // namespace

INSTANTIATE_TEST_SUITE_P(Matrix, EnginesBitExact, ::testing::ValuesIn(matrix()), caseName);

// Timing never changes results: no cache, a 4 KB direct-mapped write-through PLRU cache, a
// 32-byte bus with a CPU quantum of 1 cycle, a slow shared link give the golden bytes and answers
// too (one SoC per process: one TEST per variant).
class EnginesTimingInvariance : public ::testing::TestWithParam<std::vector<std::string>> {};

TEST_P(EnginesTimingInvariance, MapAndAnswersDoNotDependOnTiming) {
  const Case c{"room", gmmap::NumberFormat::kFloat19, gmmap::FreeBasesMethod::kOccupiedGaussians,
               16, gmmap::SlopeMode::kApproximate};
  const VpResult vp = runVp(c, GetParam());
  expectSame(runGolden(c), vp, "timing variant");
  EXPECT_GT(vp.summary.accel.frame_cycles, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, EnginesTimingInvariance,
    ::testing::Values(std::vector<std::string>{"accel.cache.size_kb=0"},
                      std::vector<std::string>{"accel.cache.size_kb=4", "accel.cache.ways=1",
                                               "accel.cache.replacement=plru",
                                               "accel.cache.write_policy=write_through"},
                      std::vector<std::string>{"bus.width_bytes=32", "cpu.quantum_cycles=1"},
                      std::vector<std::string>{"io.link.bytes_per_second=50e6",
                                               "clocks.query_hz=100e6"},
                      std::vector<std::string>{"accel.regression.pipelined=true",
                                               "accel.regression.units=3",
                                               "accel.rtree.box_test_lanes=1"}));

// The regression unit's structure shows in its busy cycles: an iterative unit (II = latency)
// charges at least the latency per evaluation, a pipelined one (II 1) far less (one SoC per
// process: one TEST per variant).
class EnginesRegressionStructure : public ::testing::TestWithParam<bool> {};

TEST_P(EnginesRegressionStructure, TheEvaluationIiShowsInTheBusyCycles) {
  const bool pipelined = GetParam();
  constexpr std::uint64_t kLatency = 100;
  Config config;
  config.set("query.coordinates=" + std::to_string(kQueries));
  config.set("firmware.report_every=0");
  config.set(std::string("accel.regression.pipelined=") + (pipelined ? "true" : "false"));
  config.set("accel.regression.evaluation_latency_cycles=" + std::to_string(kLatency));
  RunOptions o;
  scenarios::SourceOptions so;
  so.scenario = "room";
  so.frames = kFrames;
  o.source = so;
  accel::QueryPhaseRecord phase;
  o.after_end = [&phase](Soc& soc) { phase = soc.accelerator().regression().phase(); };
  RunSummary summary;
  ASSERT_EQ(run(config, o, &summary), 0) << summary.message;
  const std::uint64_t evaluations = phase.counters.evaluations;
  ASSERT_GT(evaluations, 0u);
  if (pipelined) {
    // A pair per cycle plus one drain of the latency per batch.
    EXPECT_LT(phase.evaluation_cycles, evaluations * kLatency / 2);
  } else {
    EXPECT_GE(phase.evaluation_cycles, evaluations * kLatency);
  }
}

INSTANTIATE_TEST_SUITE_P(Units, EnginesRegressionStructure, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? std::string("pipelined") : std::string("iterative");
                         });

// A map that outgrows the global buffer (memories.glb.size_bytes): the frame that does not fit
// ends with BUFFER_FULL on the error interrupt, the firmware reports it, writes the cache back and
// exits 3; the buffer holds the map of the frames before it, byte for byte the golden model's
// with the same capacity (whose transaction rolled the failing frame back).
TEST(EnginesBufferFull, SmallBufferRaisesBufferFullAndKeepsTheMap) {
  constexpr int kSourceFrames = 8;
  scenarios::SourceOptions so;
  so.scenario = "room";
  so.frames = kSourceFrames;
  const auto src = scenarios::openSource(so);
  gmmap::GmmapParams chip = src->params();  // the chip's default options on the scenario's params
  chip.number_format = gmmap::NumberFormat::kFloat19;
  chip.free_bases = gmmap::FreeBasesMethod::kOccupiedGaussians;
  chip.slope = gmmap::SlopeMode::kApproximate;
  // The capacity: just above the map after the first frame (64-byte lines), so a later frame
  // overflows it.
  std::uint32_t first_hw = 0;
  {
    gmmap::HostByteStorage storage;
    gmmap::HostMap map(storage, src->intrinsics(), chip);
    gmmap::HostMapBuilder builder(map);
    const scenarios::Frame f0 = src->frame(0);
    builder.integrate(f0.depth, f0.pose);
    first_hw = map.store().highWaterBytes();
  }
  const std::uint32_t capacity = std::max<std::uint32_t>(1024, (first_hw + 64 + 63) / 64 * 64);
  // Golden with that capacity: the frame that throws, and the bytes after its rollback.
  gmmap::HostByteStorage storage(capacity);
  gmmap::HostMap map(storage, src->intrinsics(), chip);
  gmmap::HostMapBuilder builder(map);
  int failing = -1;
  for (int f = 0; f < src->frameCount() && failing < 0; ++f) {
    const scenarios::Frame frame = src->frame(f);
    try {
      builder.integrate(frame.depth, frame.pose);
    } catch (const gmmap::BufferFullError&) {
      failing = f;
    }
  }
  ASSERT_GT(failing, 0) << "the map of " << kSourceFrames << " frames fits " << capacity << " B";
  const std::uint32_t hw = map.store().highWaterBytes();
  ASSERT_LE(hw, capacity);

  Config config;
  config.set("memories.glb.size_bytes=" + std::to_string(capacity));
  config.set("query.coordinates=100");
  RunOptions o;
  o.source = so;
  std::vector<std::uint8_t> glb;
  std::vector<accel::AccelFrameRecord> records;
  std::uint64_t occupied = 0, free = 0, error_edges = 0;
  o.after_end = [&](Soc& soc) {
    error_edges = soc.accelerator().errorLine().risingEdges();
    const bus::GlobalBuffer& g = soc.globalBuffer();
    glb.assign(g.data(), g.data() + g.size());
    records = soc.accelerator().frames();
    occupied = soc.accelerator().gm().map().occupiedCount();
    free = soc.accelerator().gm().map().freeCount();
  };
  RunSummary s;
  testing::internal::CaptureStdout();
  const int code = run(config, o, &s);
  const std::string console = testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, 3) << s.message;
  EXPECT_EQ(s.firmware_exit_code, 3);
  EXPECT_NE(
      console.find("frame " + std::to_string(failing) +
                   ": accelerator error 6 (map buffer full (frame rolled back)) in engine page 6"),
      std::string::npos)
      << console;
  EXPECT_NE(console.find("map kept: "), std::string::npos) << console;
  EXPECT_EQ(console.find("queries done"), std::string::npos) << console;
  // The accelerator's records: `failing` frames done, then the frame that did not fit, then the
  // firmware's flush.
  ASSERT_EQ(records.size(), static_cast<std::size_t>(failing) + 2);
  for (int f = 0; f < failing; ++f)
    EXPECT_EQ(records[static_cast<std::size_t>(f)].error, 0u) << f;
  EXPECT_EQ(records[static_cast<std::size_t>(failing)].error, GLEANMER_ACCEL_ERR_BUFFER_FULL);
  EXPECT_EQ(records.back().kind, accel::AccelFrameRecord::Kind::kFlush);
  EXPECT_EQ(records.back().error, 0u);
  EXPECT_EQ(error_edges, 1u);  // the error interrupt line rose once, for the failing frame
  // The map: the golden map of the frames before the failing one, byte for byte.
  EXPECT_EQ(occupied, map.occupiedCount());
  EXPECT_EQ(free, map.freeCount());
  ASSERT_EQ(glb.size(), capacity);
  std::size_t first_diff = hw;
  for (std::size_t i = 0; i < hw; ++i) {
    if (glb[i] != storage.bytes()[i]) {
      first_diff = i;
      break;
    }
  }
  EXPECT_EQ(first_diff, hw) << "the global buffer differs from the rolled-back golden map";
}
