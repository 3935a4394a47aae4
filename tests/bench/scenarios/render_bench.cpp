// Rendering speed: ms per 640x480 frame of the built-in scenarios on one core (Render), and its
// wall time on two threads (Render2T); the noise-free ray casting alone with ray packets
// (TrueDepth), one ray at a time (TrueDepthOneRay) and on two threads (TrueDepth2T); single rays
// through Scene::castRay, the ray-sampled labels, and loading (parse + scene build).
//
// Time per iteration is ms per frame (Render, TrueDepth; wall time for the 2T ones), us per
// 1000 rays (CastRay1000).
// Each benchmark cycles through views spread over the whole trajectory (frame 37 k mod N), so
// the figure is an average over the scenario rather than one lucky view.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>

#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/ray_labels.h"

namespace gs = gleanmer::scenarios;

namespace {

const gs::Scenario& scenario(const std::string& name) {
  static std::map<std::string, std::unique_ptr<gs::Scenario>> cache;
  auto& s = cache[name];
  if (!s) s = gs::loadScenario(name);
  return *s;
}

void renderFrame(benchmark::State& state, const std::string& name) {
  const gs::Scenario& sc = scenario(name);
  int k = 0;
  for (auto _ : state) {
    gs::Frame f = sc.frame((37 * k++) % sc.frameCount());
    benchmark::DoNotOptimize(f.depth.units.data());
  }
  state.SetItemsProcessed(state.iterations() * sc.intrinsics().width * sc.intrinsics().height);
}

// The sensor image on `threads` threads (the caller's and threads - 1 started per frame): the
// wall time of one frame.
void renderFrameThreads(benchmark::State& state, const std::string& name, int threads) {
  const gs::Scenario& sc = scenario(name);
  int k = 0;
  for (auto _ : state) {
    const int index = (37 * k++) % sc.frameCount();
    auto img = sc.renderer().render(sc.pose(index), index, {.threads = threads});
    benchmark::DoNotOptimize(img.units.data());
  }
  state.SetItemsProcessed(state.iterations() * sc.intrinsics().width * sc.intrinsics().height);
}

void trueDepth(benchmark::State& state, const std::string& name,
               const gs::RenderExecution& execution) {
  const gs::Scenario& sc = scenario(name);
  std::vector<float> z;
  int k = 0;
  for (auto _ : state) {
    sc.renderer().renderTrueDepth(sc.pose((37 * k++) % sc.frameCount()), z, nullptr, execution);
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations() * sc.intrinsics().width * sc.intrinsics().height);
}

void castRay(benchmark::State& state, const std::string& name) {
  // Single rays from the trajectory's camera positions in random directions: the general path
  // (BVH walk per ray) that ground-truth tools use.
  const gs::Scenario& sc = scenario(name);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int k = 0;
  for (auto _ : state) {
    const Eigen::Vector3f o = sc.pose((37 * k++) % sc.frameCount()).translation;
    for (int i = 0; i < 1000; ++i) {
      const Eigen::Vector3f d = Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized();
      benchmark::DoNotOptimize(sc.scene()->castRay(o, d, 50.0f));
    }
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}

void rayLabels(benchmark::State& state, const std::string& name) {
  const gs::Scenario& sc = scenario(name);
  const gs::Frame f = sc.frame(0);
  for (auto _ : state) {
    auto labels = gs::sampleRayLabels(f, sc.intrinsics(), sc.params().max_depth, 4);
    benchmark::DoNotOptimize(labels.data());
    state.counters["labels"] = static_cast<double>(labels.size());
  }
}

void load(benchmark::State& state, const std::string& name) {
  for (auto _ : state) {
    auto s = gs::loadScenario(name);
    benchmark::DoNotOptimize(s.get());
  }
}

const int kRegistered = [] {
  for (const char* name : {"room", "city", "forest"}) {
    benchmark::RegisterBenchmark((std::string("Render/") + name).c_str(), renderFrame, name)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("Render2T/") + name).c_str(), renderFrameThreads,
                                 name, 2)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark((std::string("TrueDepth/") + name).c_str(), trueDepth, name,
                                 gs::RenderExecution{})
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("TrueDepthOneRay/") + name).c_str(), trueDepth, name,
                                 gs::RenderExecution{.threads = 1, .packets = false})
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("TrueDepth2T/") + name).c_str(), trueDepth, name,
                                 gs::RenderExecution{.threads = 2, .packets = true})
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark((std::string("CastRay1000/") + name).c_str(), castRay, name)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark((std::string("RayLabels/") + name).c_str(), rayLabels, name)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("Load/") + name).c_str(), load, name)
        ->Unit(benchmark::kMillisecond);
  }
  return 0;
}();

}  // namespace
