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

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <random>

#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/coherent_ray_caster.h"
#include "gleanmer/scenarios/ray_labels.h"
#if defined(GLEANMER_HAVE_EMBREE)
#include "embree_ray_caster.h"
#endif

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

#if defined(GLEANMER_HAVE_EMBREE)
// Steps 1-2's casts on the same rays, by CoherentRayCaster (PacketCasts) or by Embree in packets
// of eight (PacketCastsEmbree) or one ray at a time (PacketCastsEmbree1; decision 0084): the
// renderer's order (tiles of 32 pixels, sub-tile rows of eight, two rows per castPackets) and
// pixelRay's rays, generated one at a time for all three. Counters: of the rays of eight frames,
// how many differ from the coherent caster's in whether they hit, else in the distance's bits,
// else only in the primitive hit.
class PacketFrame {
 public:
  explicit PacketFrame(const gs::Scenario& sc) : sc_(sc), embree_(*sc.scene()) {}

  // Casts every ray of frame `index`, calling `out(u, v, packet)` per packet.
  // mode: 0 CoherentRayCaster, 1 Embree packets of eight, 2 Embree one ray at a time.
  template <typename Out>
  void cast(int index, int mode, Out&& out) {
    const bool embree = mode != 0;
    using Packet = gs::CoherentRayCaster::Packet;
    const gs::DepthRenderer& r = sc_.renderer();
    const gleanmer::gmmap::Pose pose = sc_.pose(index);
    const int w = sc_.intrinsics().width;
    const int h = sc_.intrinsics().height;
    const float max_z = sc_.sensor().max_range_m;
    float n_max = 0.0f;
    for (int v : {0, h - 1}) {
      for (int u : {0, w - 1})
        n_max = std::max(n_max, r.pixelRay(pose, u, v).length);
    }
    gs::CoherentRayCaster caster(*sc_.scene(), pose.translation);
    if (embree) embree_.setOrigin(pose.translation);
    std::uint32_t hint = gs::CoherentRayCaster::kNoPrimitive;
    Packet packets[2];
    auto fill = [&](Packet& p, int u0, int v) {
      for (int i = 0; i < Packet::kRays; ++i) {
        const auto ray = r.pixelRay(pose, u0 + i, v);
        for (int a = 0; a < 3; ++a)
          p.dir[a][i] = ray.dir[a];
        p.max_range[i] = max_z * ray.length;
      }
    };
    for (int v0 = 0; v0 + kTile <= h; v0 += kTile) {
      for (int u0 = 0; u0 + kTile <= w; u0 += kTile) {
        if (!embree) {
          const Eigen::Vector3f corners[4] = {r.pixelRay(pose, u0, v0).dir,
                                              r.pixelRay(pose, u0 + kTile - 1, v0).dir,
                                              r.pixelRay(pose, u0 + kTile - 1, v0 + kTile - 1).dir,
                                              r.pixelRay(pose, u0, v0 + kTile - 1).dir};
          caster.setBundle(corners, max_z * n_max);
        }
        for (int sv = v0; sv < v0 + kTile; sv += 8) {
          for (int su = u0; su < u0 + kTile; su += 8) {
            for (int v = sv; v < sv + 8; v += 2) {
              fill(packets[0], su, v);
              fill(packets[1], su, v + 1);
              if (embree) {
                embree_.castPacket(packets[0], mode == 2);
                embree_.castPacket(packets[1], mode == 2);
              } else {
                caster.castPackets(packets[0], packets[1], hint);
              }
              out(su, v, packets[0]);
              out(su, v + 1, packets[1]);
            }
          }
        }
      }
    }
  }

 private:
  static constexpr int kTile = 32;
  const gs::Scenario& sc_;
  gs::EmbreeRayCaster embree_;
};

void packetCasts(benchmark::State& state, const std::string& name, int mode) {
  const gs::Scenario& sc = scenario(name);
  PacketFrame frame(sc);
  using Packet = gs::CoherentRayCaster::Packet;
  float sum = 0.0f;
  int k = 0;
  for (auto _ : state) {
    frame.cast((37 * k++) % sc.frameCount(), mode,
               [&](int, int, const Packet& p) { sum += p.t[0]; });
  }
  benchmark::DoNotOptimize(sum);
  // Agreement, outside the timed loop.
  struct Result {
    bool hit;
    float t;
    std::uint32_t primitive;
  };
  const int w = sc.intrinsics().width;
  std::vector<Result> ours(static_cast<std::size_t>(w) * sc.intrinsics().height);
  double hit_differs = 0.0, t_differs = 0.0, primitive_differs = 0.0;
  for (int f = 0; f < 8; ++f) {
    const int index = (97 * f) % sc.frameCount();
    frame.cast(index, 0, [&](int u, int v, const Packet& p) {
      for (int i = 0; i < Packet::kRays; ++i)
        ours[static_cast<std::size_t>(v) * w + u + i] = {p.hit[i], p.t[i], p.primitive[i]};
    });
    frame.cast(index, mode, [&](int u, int v, const Packet& p) {
      for (int i = 0; i < Packet::kRays; ++i) {
        const Result& o = ours[static_cast<std::size_t>(v) * w + u + i];
        if (o.hit != p.hit[i]) {
          hit_differs += 1.0;
        } else if (o.hit && std::memcmp(&o.t, &p.t[i], 4) != 0) {
          t_differs += 1.0;
        } else if (o.hit && o.primitive != p.primitive[i]) {
          primitive_differs += 1.0;
        }
      }
    });
  }
  state.counters["hit_differs"] = hit_differs;
  state.counters["t_differs"] = t_differs;
  state.counters["primitive_differs"] = primitive_differs;
  state.SetItemsProcessed(state.iterations() * sc.intrinsics().width * sc.intrinsics().height);
}
#endif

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
#if defined(GLEANMER_HAVE_EMBREE)
    benchmark::RegisterBenchmark((std::string("PacketCasts/") + name).c_str(), packetCasts, name, 0)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("PacketCastsEmbree/") + name).c_str(), packetCasts,
                                 name, 1)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("PacketCastsEmbree1/") + name).c_str(), packetCasts,
                                 name, 2)
        ->Unit(benchmark::kMillisecond);
#endif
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
