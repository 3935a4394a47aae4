// Google Benchmarks of the golden GMMap model, single-threaded: construction frames/s at
// 640x480 and query coordinates/s, one at a time and in batches (docs/architecture.md "Golden
// model"). items_per_second is frames/s for construction and coordinates/s for queries.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "gleanmer/gmmap/host.h"
#include "gleanmer/gmmap/query_workload.h"
#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/frame_source.h"
#include "synthetic_room.h"

namespace gm = gleanmer::gmmap;

namespace {

constexpr int kFrames = 30;

const std::vector<gm::RawDepthImage>& roomFrames() {
  static std::vector<gm::RawDepthImage> frames;
  if (frames.empty()) {
    gm::testing::SyntheticRoom room;
    const gm::CameraIntrinsics k;  // 640 x 480, f = 525
    for (int i = 0; i < kFrames; ++i) {
      frames.push_back(
          room.render(k, gm::testing::SyntheticRoom::trajectory(2 * i), 5000.0f, 0.003f, i + 1));
    }
  }
  return frames;
}

gm::GmmapParams paramsFor(int free_bases, int number_format, int slope) {
  gm::GmmapParams p = gm::presetTumRoom();
  p.free_bases =
      free_bases ? gm::FreeBasesMethod::kOccupiedGaussians : gm::FreeBasesMethod::kPixelRays;
  p.number_format = number_format ? gm::NumberFormat::kFloat19 : gm::NumberFormat::kFloat32;
  p.slope = slope ? gm::SlopeMode::kApproximate : gm::SlopeMode::kExact;
  return p;
}

// The built-in scenarios (640 x 480): every 10th of their first frames, rendered
// once (rendering is not timed).
struct ScenarioFrames {
  std::unique_ptr<gleanmer::scenarios::FrameSource> src;
  std::vector<gleanmer::scenarios::Frame> frames;
  explicit ScenarioFrames(const char* name, int count, int stride)
      : src(gleanmer::scenarios::openScenario(name)) {
    for (int i = 0; i < count; ++i)
      frames.push_back(src->frame((i * stride) % src->frameCount()));
  }
};

const ScenarioFrames& scenarioFrames(const char* name) {
  static ScenarioFrames room("room", 60, 10), city("city", 30, 10), forest("forest", 30, 10);
  const std::string n = name;
  return n == "room" ? room : (n == "city" ? city : forest);
}

// Args: free bases (0 pixel rays, 1 occupied Gaussians), number format (0 f32, 1 f19), slope.
template <int kScene>
void BM_ConstructionScenario(benchmark::State& state) {
  static const char* kNames[] = {"room", "city", "forest"};
  const ScenarioFrames& sf = scenarioFrames(kNames[kScene]);
  gm::GmmapParams p = sf.src->params();
  p.free_bases =
      state.range(0) ? gm::FreeBasesMethod::kOccupiedGaussians : gm::FreeBasesMethod::kPixelRays;
  p.number_format = state.range(1) ? gm::NumberFormat::kFloat19 : gm::NumberFormat::kFloat32;
  p.slope = state.range(2) ? gm::SlopeMode::kApproximate : gm::SlopeMode::kExact;
  gm::HostByteStorage storage(64u << 20);
  gm::HostMap map(storage, sf.src->intrinsics(), p);
  gm::HostMapBuilder builder(map);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& f = sf.frames[i % sf.frames.size()];
    builder.integrate(f.depth, f.pose);
    ++i;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(i));
  state.counters["gaussians"] = static_cast<double>(map.occupiedCount() + map.freeCount());
}
BENCHMARK_TEMPLATE(BM_ConstructionScenario, 0)
    ->Name("BM_ConstructionRoom640x480")
    ->ArgNames({"occ_bases", "f19", "approx_slope"})
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    ->Args({0, 1, 0})
    ->Args({0, 0, 1})
    ->Args({1, 1, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ConstructionScenario, 1)
    ->Name("BM_ConstructionCity640x480")
    ->ArgNames({"occ_bases", "f19", "approx_slope"})
    ->Args({0, 0, 0})
    ->Args({1, 1, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ConstructionScenario, 2)
    ->Name("BM_ConstructionForest640x480")
    ->ArgNames({"occ_bases", "f19", "approx_slope"})
    ->Args({0, 0, 0})
    ->Args({1, 1, 1})
    ->Unit(benchmark::kMillisecond);

// Args: free bases (0 pixel rays, 1 occupied Gaussians), number format (0 f32, 1 f19), slope.
void BM_ConstructionSyntheticRoom640x480(benchmark::State& state) {
  const auto& frames = roomFrames();
  const gm::GmmapParams p =
      paramsFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                static_cast<int>(state.range(2)));
  gm::HostByteStorage storage(64u << 20);
  gm::HostMap map(storage, gm::CameraIntrinsics{}, p);
  gm::HostMapBuilder builder(map);
  std::size_t i = 0;
  for (auto _ : state) {
    builder.integrate(frames[i % kFrames],
                      gm::testing::SyntheticRoom::trajectory(2 * static_cast<int>(i % kFrames)));
    ++i;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(i));
  state.counters["gaussians"] = static_cast<double>(map.occupiedCount() + map.freeCount());
}
BENCHMARK(BM_ConstructionSyntheticRoom640x480)
    ->ArgNames({"occ_bases", "f19", "approx_slope"})
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    ->Args({0, 1, 0})
    ->Args({0, 0, 1})
    ->Args({1, 1, 1})
    ->Unit(benchmark::kMillisecond);

// A map of the built-in room (the benchmark's room frames) and trajectory queries through it.
struct QueryFixture {
  gm::HostByteStorage storage{64u << 20};
  std::unique_ptr<gm::HostMap> map;
  std::vector<gm::Vec3> queries;
  explicit QueryFixture(int number_format) {
    const ScenarioFrames& sf = scenarioFrames("room");
    gm::GmmapParams p = sf.src->params();
    p.number_format = number_format ? gm::NumberFormat::kFloat19 : gm::NumberFormat::kFloat32;
    map = std::make_unique<gm::HostMap>(storage, sf.src->intrinsics(), p);
    gm::HostMapBuilder b(*map);
    for (const auto& f : sf.frames) b.integrate(f.depth, f.pose);
    gm::Box3 bounds;
    map->bounds(bounds);
    queries = gm::trajectoryQueries(bounds, 100000, {1, 0.1f});
  }
};

// Args: batch size, number format.
void BM_QueryTrajectory(benchmark::State& state) {
  static QueryFixture f32(0), f19(1);
  QueryFixture& f = state.range(1) ? f19 : f32;
  gm::HostRegressor reg(*f.map);
  std::vector<gm::Occupancy> out(f.queries.size());
  const int batch = static_cast<int>(state.range(0));
  for (auto _ : state) {
    reg.queryAll(f.queries, batch, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(f.queries.size()));
  const double n = static_cast<double>(reg.counters().coordinates);
  state.counters["evals_per_coord"] = static_cast<double>(reg.counters().evaluations) / n;
  state.counters["node_visits_per_coord"] =
      static_cast<double>(reg.rtreeCounters().search_node_visits) / n;
}
BENCHMARK(BM_QueryTrajectory)
    ->ArgNames({"batch", "f19"})
    ->Args({1, 0})
    ->Args({16, 0})
    ->Args({16, 1})
    ->Args({64, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
