#pragma once
// What the whole-VP benchmarks share (bench_platform_frame, bench_accel): a frame source served
// from memory with another source's camera and parameters, and the frame-loop harness, which
// runs the source through gleanmer-vp (platform::run: host link, frame-loop firmware on the CPU,
// accelerator) once per benchmark iteration and reports the run's own host seconds as the
// iteration time (manual time: rendering the frames before the run is not timed). SystemC
// elaborates once per process, so these benchmarks use Iterations(1) and one case per process.
#include <benchmark/benchmark.h>

#include <initializer_list>
#include <string>

#include "gleanmer/platform/config.h"
#include "gleanmer/platform/run_options.h"
#include "gleanmer/platform/run_summary.h"
#include "gleanmer/scenarios/frame_source.h"

namespace gleanmer::bench {

// A frame source with the intrinsics and parameters of `inner` (copied: the frames it serves
// are its own, held or derived in memory).
class InnerCameraSource : public scenarios::FrameSource {
 public:
  explicit InnerCameraSource(const scenarios::FrameSource& inner)
      : k_(inner.intrinsics()), params_(inner.params()) {}
  const gmmap::CameraIntrinsics& intrinsics() const override { return k_; }
  const gmmap::GmmapParams& params() const override { return params_; }

 private:
  gmmap::CameraIntrinsics k_;
  gmmap::GmmapParams params_;
};

// Runs `source` through the VP once per iteration of `state`, with firmware.report_every=0 (only
// the final console lines) and then `settings` (KEY=VALUE, as --set) on the default config;
// `summary` is the last run's. Returns false, the benchmark skipped with an error, when a run
// does not exit 0.
inline bool runFrameLoop(benchmark::State& state, const scenarios::FrameSource& source,
                         std::initializer_list<std::string> settings,
                         platform::RunSummary& summary) {
  platform::Config config;
  config.set("firmware.report_every=0");
  for (const std::string& s : settings)
    config.set(s);
  platform::RunOptions options;
  options.source_object = &source;
  for (auto _ : state) {
    if (platform::run(config, options, &summary) != 0) {
      state.SkipWithError("the run did not exit 0");
      return false;
    }
    state.SetIterationTime(summary.host_seconds);
  }
  return true;
}

}  // namespace gleanmer::bench
