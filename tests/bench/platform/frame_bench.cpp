// Simulation speed of the frame pipeline: host time per 640x480 frame through the host link
// (IO), the depth decoder and the frame-loop firmware on the CPU (target: <= 5 ms).
// The room scenario's first frame is rendered once before timing (the renderer is the scenarios
// library's cost, measured by its own benchmark); the timed part is gleanmer-vp's simulation
// of N frames (sc_start), reported as ms per frame. SystemC elaborates once per process, so each
// benchmark runs one iteration of N frames with manual timing.
#include <benchmark/benchmark.h>

#include <memory>

#include "gleanmer/scenarios/source_options.h"
#include "vp_run_bench.h"

namespace {

using namespace gleanmer;

// Frame 0 of a source, served `frames` times with the frame index and a moving pose.
class RepeatedFrame : public bench::InnerCameraSource {
 public:
  RepeatedFrame(const scenarios::FrameSource& inner, int frames)
      : InnerCameraSource(inner), frame_(inner.frame(0)), frames_(frames) {}
  std::string name() const override { return "room frame 0 (repeated)"; }
  int frameCount() const override { return frames_; }
  scenarios::Frame frame(int index) const override {
    scenarios::Frame f = frame_;
    f.index = index;
    f.pose.translation.x() += 0.01f * static_cast<float>(index);
    return f;
  }

 private:
  scenarios::Frame frame_;
  int frames_;
};

void BM_FrameThroughIoDecoderFirmware(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  scenarios::SourceOptions so;
  so.scenario = "room";
  so.frames = 1;
  const std::unique_ptr<scenarios::FrameSource> room = scenarios::openSource(so);
  const RepeatedFrame source(*room, frames);
  platform::RunSummary summary;
  if (!bench::runFrameLoop(state, source, {}, summary)) return;
  state.counters["ms_per_frame"] = summary.hostMsPerFrame();
  state.counters["frames"] = static_cast<double>(summary.framesDone());
  state.counters["sim_cycles_per_s"] =
      static_cast<double>(summary.soc_cycles) / summary.host_seconds;
  state.counters["sim_fps"] = summary.simulatedFps();
}
BENCHMARK(BM_FrameThroughIoDecoderFirmware)
    ->Arg(20)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

// libsystemc.so references sc_main; Google Benchmark provides main().
int sc_main(int, char*[]) {
  return 0;
}
