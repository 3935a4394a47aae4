#pragma once
// A FrameSource that produces the next frames of another source on background threads while
// the caller works on the current one (rendering then overlaps with mapping or simulation, and
// with two workers a caller that is faster than the renderer gets frames from both cores).
//
// frame(i) returns exactly inner->frame(i): frames are pure functions of their index, so only
// *when* a frame is computed changes, never its bytes. Sequential access (0, 1, 2, ...) gains
// most; any other order is correct and falls back to computing in the caller. An error of the
// inner source (e.g. a corrupt file) is raised in the caller, by computing that frame again
// there. Requires inner->frame() to be safe to call from several threads at once, which every
// source of this library is (the renderer's scratch memory is per thread).

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "gleanmer/scenarios/frame_source.h"

namespace gleanmer::scenarios {

class PrefetchSource : public FrameSource {
 public:
  // Keeps up to max(ahead, workers) frames ready beyond the last one requested, produced by
  // `workers` threads (default: defaultWorkers()).
  explicit PrefetchSource(std::unique_ptr<FrameSource> inner, int ahead = 2, int workers = 0);
  // Two on a machine with two or more cores, else one.
  static int defaultWorkers();
  ~PrefetchSource() override;
  PrefetchSource(const PrefetchSource&) = delete;
  PrefetchSource& operator=(const PrefetchSource&) = delete;

  std::string name() const override { return inner_->name(); }
  const gmmap::CameraIntrinsics& intrinsics() const override { return inner_->intrinsics(); }
  const gmmap::GmmapParams& params() const override { return inner_->params(); }
  int frameCount() const override { return inner_->frameCount(); }
  Frame frame(int index) const override;
  const Scene* scene() const override { return inner_->scene(); }
  const FrameSource& innermost() const override { return inner_->innermost(); }

 private:
  void work();

  std::unique_ptr<FrameSource> inner_;
  int ahead_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  mutable std::map<int, Frame> ready_;
  mutable int cursor_ = 0;  // next index the worker produces
  mutable int limit_ = 0;   // the worker produces indices below this
  mutable std::set<int> busy_;  // indices the workers are producing
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

// Wraps `src` in a PrefetchSource.
std::unique_ptr<FrameSource> prefetch(std::unique_ptr<FrameSource> src, int ahead = 2,
                                      int workers = 0);

}  // namespace gleanmer::scenarios
