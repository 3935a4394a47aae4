#include "gleanmer/scenarios/source_options.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "gleanmer/scenarios/builtin_scenarios.h"
#include "gleanmer/scenarios/cached_scenario.h"
#include "gleanmer/scenarios/input_error.h"
#include "gleanmer/scenarios/tartanair.h"
#include "gleanmer/scenarios/tum.h"

namespace gleanmer::scenarios {
namespace {

// Forwards everything to `inner`, with a different params() (dataset preset) and/or fewer frames.
class AdjustedSource : public FrameSource {
 public:
  AdjustedSource(std::unique_ptr<FrameSource> inner, int frames, const gmmap::GmmapParams& params)
      : inner_(std::move(inner)), frames_(frames), params_(params) {}
  std::string name() const override { return inner_->name(); }
  const gmmap::CameraIntrinsics& intrinsics() const override { return inner_->intrinsics(); }
  const gmmap::GmmapParams& params() const override { return params_; }
  int frameCount() const override { return frames_; }
  Frame frame(int index) const override {
    if (index < 0 || index >= frames_) {
      throw std::out_of_range("source '" + name() + "': frame " + std::to_string(index) +
                              " out of range [0, " + std::to_string(frames_) + ")");
    }
    return inner_->frame(index);
  }
  const Scene* scene() const override { return inner_->scene(); }
  const FrameSource& innermost() const override { return inner_->innermost(); }

 private:
  std::unique_ptr<FrameSource> inner_;
  int frames_;
  gmmap::GmmapParams params_;
};

// `frames` frames walking `inner` back and forth (walkBackAndForth).
class BackAndForthSource : public FrameSource {
 public:
  BackAndForthSource(std::unique_ptr<FrameSource> inner, int frames)
      : inner_(std::move(inner)), frames_(frames) {}
  std::string name() const override { return inner_->name(); }
  const gmmap::CameraIntrinsics& intrinsics() const override { return inner_->intrinsics(); }
  const gmmap::GmmapParams& params() const override { return inner_->params(); }
  int frameCount() const override { return frames_; }
  Frame frame(int index) const override {
    if (index < 0 || index >= frames_) {
      throw std::out_of_range("source '" + name() + "': frame " + std::to_string(index) +
                              " out of range [0, " + std::to_string(frames_) + ")");
    }
    const int n = inner_->frameCount();
    Frame f = inner_->frame(backAndForthIndex(index, n));
    if (n > 1) {
      // Leg `leg` of the walk starts at time first + leg * span; a backward leg runs the
      // source's timestamps mirrored, so time keeps increasing.
      std::call_once(span_once_, [this, n] {
        first_s_ = inner_->frame(0).timestamp_s;
        last_s_ = inner_->frame(n - 1).timestamp_s;
      });
      const int leg = index / (n - 1);
      const double in_leg = leg % 2 == 0 ? f.timestamp_s - first_s_ : last_s_ - f.timestamp_s;
      f.timestamp_s = first_s_ + leg * (last_s_ - first_s_) + in_leg;
    }
    f.index = index;
    return f;
  }
  const Scene* scene() const override { return inner_->scene(); }
  const FrameSource& innermost() const override { return inner_->innermost(); }

 private:
  std::unique_ptr<FrameSource> inner_;
  int frames_;
  mutable std::once_flag span_once_;
  mutable double first_s_ = 0.0;
  mutable double last_s_ = 0.0;
};

std::atomic<bool> g_frame_cache_enabled{true};

}  // namespace

void setFrameCacheEnabled(bool enabled) { g_frame_cache_enabled.store(enabled); }
bool frameCacheEnabled() { return g_frame_cache_enabled.load(); }

int backAndForthIndex(long long walked, int length) {
  if (length <= 1 || walked < 0) return 0;
  const long long period = 2LL * (length - 1);
  const long long k = walked % period;
  return static_cast<int>(k < length ? k : period - k);
}

std::unique_ptr<FrameSource> walkBackAndForth(std::unique_ptr<FrameSource> src, int frames) {
  return std::make_unique<BackAndForthSource>(std::move(src), frames);
}

std::string describeSource(const SourceOptions& opts) {
  if (!opts.tum_dir.empty()) return "tum " + opts.tum_dir;
  if (!opts.tartanair_dir.empty()) return "tartanair " + opts.tartanair_dir;
  return "scenario " + (opts.scenario.empty() ? std::string("room") : opts.scenario);
}

std::unique_ptr<FrameSource> limitFrames(std::unique_ptr<FrameSource> src, int frames) {
  if (frames < 0 || frames >= src->frameCount()) return src;
  const gmmap::GmmapParams p = src->params();
  return std::make_unique<AdjustedSource>(std::move(src), frames, p);
}

std::unique_ptr<FrameSource> openSource(const SourceOptions& opts) {
  const int given = (opts.scenario.empty() ? 0 : 1) + (opts.tum_dir.empty() ? 0 : 1) +
                    (opts.tartanair_dir.empty() ? 0 : 1);
  if (given > 1) throw InputError("--scenario, --tum and --tartanair exclude each other");
  if (opts.frames == 0 || opts.frames < -1) {
    throw InputError("--frames must be a positive number of frames, got " +
                     std::to_string(opts.frames));
  }
  if (!opts.dataset_preset.empty() && opts.tum_dir.empty() && opts.tartanair_dir.empty()) {
    throw InputError(
        "--dataset-preset applies to --tum and --tartanair only (a scenario has its "
        "own GMMap parameters)");
  }
  if (opts.depth_scale != 0.0f && opts.tartanair_dir.empty()) {
    throw InputError("--depth-scale applies to --tartanair only");
  }
  std::unique_ptr<FrameSource> src;
  if (!opts.tum_dir.empty()) {
    src = openTum(opts.tum_dir);
  } else if (!opts.tartanair_dir.empty()) {
    float scale = opts.depth_scale;
    if (scale == 0.0f) scale = sequenceDepthScale(opts.tartanair_dir);
    if (scale == 0.0f) scale = 1000.0f;
    src = openTartanAir(opts.tartanair_dir, scale);
  } else {
    std::unique_ptr<Scenario> sc = loadScenario(opts.scenario.empty() ? "room" : opts.scenario);
    if (opts.frame_cache && frameCacheEnabled()) {
      src = withFrameCache(std::move(sc), std::make_shared<FrameCache>(
                                              FrameCache::defaultDir(), FrameCache::defaultMaxBytes()));
    } else {
      src = std::move(sc);
    }
  }
  if (!opts.dataset_preset.empty()) {
    gmmap::GmmapParams p;
    try {
      p = gmmap::presetByName(opts.dataset_preset);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--dataset-preset: ") + e.what());
    }
    const int n = src->frameCount();
    src = std::make_unique<AdjustedSource>(std::move(src), n, p);
  }
  if (opts.back_and_forth && opts.frames > src->frameCount()) {
    return walkBackAndForth(std::move(src), opts.frames);
  }
  if (opts.frames > src->frameCount()) {
    spdlog::warn("{} has {} frames; --frames {} uses all of them", describeSource(opts),
                 src->frameCount(), opts.frames);
  }
  return limitFrames(std::move(src), opts.frames);
}

}  // namespace gleanmer::scenarios
