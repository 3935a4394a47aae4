// Simulation speed of the accelerator engines: the room scenario's 640x480
// frames through the full VP (host link, frame-loop firmware on the CPU, decoder, SS, SF, FGBG,
// fusion, Gaussian management with the cache over AXI, regression), in frames per host second,
// against the golden model's own host time per frame (gmmap::HostMapBuilder::integrate on the
// same frames with the same options, in the same process); then the query phase in coordinates
// per host second. The frames are rendered into memory before anything is timed (rendering is
// the scenarios library's cost, measured by its own benchmark).
//
// SystemC elaborates once per process: run one case per process, e.g.
//   build/eng/bench/bench_accel --benchmark_filter=BM_RoomThroughVp/60/200000
// (the smoke ctest runs BM_RoomThroughVp/4/2000).
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <vector>

#include "gleanmer/gmmap/host.h"
#include "gleanmer/scenarios/source_options.h"
#include "vp_run_bench.h"

namespace {

using namespace gleanmer;
using Clock = std::chrono::steady_clock;

// The first `frames` frames of a source, held in memory.
class InMemorySource : public bench::InnerCameraSource {
 public:
  InMemorySource(const scenarios::FrameSource& inner, int frames)
      : InnerCameraSource(inner), name_(inner.name()) {
    for (int i = 0; i < frames && i < inner.frameCount(); ++i)
      frames_.push_back(inner.frame(i));
  }
  std::string name() const override { return name_ + " (in memory)"; }
  int frameCount() const override { return static_cast<int>(frames_.size()); }
  scenarios::Frame frame(int index) const override {
    return frames_.at(static_cast<std::size_t>(index));
  }

 private:
  std::string name_;
  std::vector<scenarios::Frame> frames_;
};

bool g_ran = false;  // one SystemC simulation per process

void BM_RoomThroughVp(benchmark::State& state) {
  if (g_ran) {
    state.SkipWithError("one SystemC run per process: select one case with --benchmark_filter");
    return;
  }
  g_ran = true;
  const int frames = static_cast<int>(state.range(0));
  const auto queries = static_cast<std::uint64_t>(state.range(1));
  scenarios::SourceOptions so;
  so.scenario = "room";
  so.frames = frames;
  const std::unique_ptr<scenarios::FrameSource> room = scenarios::openSource(so);
  const InMemorySource source(*room, frames);

  // The golden model with the chip's default options (float19, gaussians, approximate).
  gmmap::GmmapParams p = source.params();
  p.number_format = gmmap::NumberFormat::kFloat19;
  p.free_bases = gmmap::FreeBasesMethod::kOccupiedGaussians;
  p.slope = gmmap::SlopeMode::kApproximate;
  gmmap::HostByteStorage storage;
  gmmap::HostMap map(storage, source.intrinsics(), p);
  gmmap::HostMapBuilder builder(map);
  const Clock::time_point g0 = Clock::now();
  for (int f = 0; f < source.frameCount(); ++f) {
    const scenarios::Frame fr = source.frame(f);
    builder.integrate(fr.depth, fr.pose);
  }
  const double golden_s = std::chrono::duration<double>(Clock::now() - g0).count();

  platform::RunSummary s;
  if (!bench::runFrameLoop(state, source, {"query.coordinates=" + std::to_string(queries)}, s)) {
    return;
  }
  const double n = static_cast<double>(s.framesDone());
  const double vp_ms = 1e3 * s.accel.host_seconds_construction / n;
  const double golden_ms = 1e3 * golden_s / static_cast<double>(source.frameCount());
  state.counters["frames"] = n;
  state.counters["vp_ms_per_frame"] = vp_ms;
  state.counters["vp_frames_per_host_s"] = 1e3 / vp_ms;
  state.counters["golden_ms_per_frame"] = golden_ms;
  state.counters["vp_over_golden"] = vp_ms / golden_ms;
  state.counters["query_coordinates"] = static_cast<double>(s.accel.query_coordinates);
  state.counters["query_host_s"] = s.accel.host_seconds_query;
  state.counters["query_coords_per_host_s"] = s.accel.hostCoordinatesPerSecond();
  state.counters["query_workload_host_s"] = s.accel.host_seconds_query_workload;
  state.counters["query_sim_coords_per_host_s"] = s.accel.hostSimulatedCoordinatesPerSecond();
  state.counters["sim_cycles_per_frame"] =
      static_cast<double>(s.accel.frame_cycles) / static_cast<double>(s.accel.frames_done);
  state.counters["sim_cycles_per_coordinate"] = s.accel.cycles_per_coordinate;
}
BENCHMARK(BM_RoomThroughVp)
    ->Args({60, 200000})
    ->Args({4, 2000})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

// libsystemc.so references sc_main; Google Benchmark provides main().
int sc_main(int, char*[]) {
  return 0;
}
