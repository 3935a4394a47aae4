#pragma once
// A scenario whose frames come from the frame cache (frame_cache.h) when an earlier run rendered
// them, and are rendered and stored otherwise. frame(i) is exactly the scenario's frame(i): the
// pose and timestamp are computed, the pixels are the scenario's own rendered bytes. A rendered
// frame is compressed and written on a writer thread of its own (off the rendering thread, which
// a simulation waits for); the frame's fill lock is held until its entry is in place. On
// destruction it finishes the pending writes and logs (info) how many frames it rendered and how
// many it read from the cache.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "gleanmer/scenarios/frame_cache.h"
#include "gleanmer/scenarios/frame_source.h"
#include "gleanmer/scenarios/scenario.h"

namespace gleanmer::scenarios {

class CachedScenario : public FrameSource {
 public:
  // `scenario` must have a frameCacheKey() (it was loaded from JSON).
  CachedScenario(std::unique_ptr<Scenario> scenario, std::shared_ptr<const FrameCache> cache);
  ~CachedScenario() override;
  CachedScenario(const CachedScenario&) = delete;
  CachedScenario& operator=(const CachedScenario&) = delete;

  std::string name() const override { return scenario_->name(); }
  const gmmap::CameraIntrinsics& intrinsics() const override { return scenario_->intrinsics(); }
  const gmmap::GmmapParams& params() const override { return scenario_->params(); }
  int frameCount() const override { return scenario_->frameCount(); }
  Frame frame(int index) const override;
  const Scene* scene() const override { return scenario_->scene(); }
  const FrameSource& innermost() const override { return *scenario_; }

  const FrameCache& cache() const { return *cache_; }
  const FrameCacheKey& key() const { return key_; }
  long long framesRendered() const { return rendered_.load(); }
  long long framesFromCache() const { return from_cache_.load(); }
  // Waits until the frames rendered so far are in the cache.
  void flush() const;

 private:
  struct PendingStore {
    FrameCache::FillLock lock;
    int index = 0;
    gmmap::RawDepthImage image;
  };
  void storeLater(PendingStore job) const;
  void writeStores() const;

  static constexpr std::size_t kMaxPending = 4;  // frames waiting for the writer (memory bound)

  std::unique_ptr<Scenario> scenario_;
  std::shared_ptr<const FrameCache> cache_;
  FrameCacheKey key_;
  mutable std::atomic<long long> rendered_{0};
  mutable std::atomic<long long> from_cache_{0};
  mutable std::mutex queue_mutex_;
  mutable std::condition_variable queue_changed_;
  mutable std::deque<PendingStore> queue_;
  mutable bool stop_ = false;
  mutable bool writing_ = false;
  mutable std::thread writer_;  // started by the first store
};

// The frames every CachedScenario of this process rendered and read so far, and the cache folder
// of the last one used (a tool's end-of-run summary).
struct FrameCacheTally {
  long long rendered = 0;
  long long from_cache = 0;
  std::string dir;
};
FrameCacheTally frameCacheTally();

// `scenario` reading and filling `cache`; the scenario itself when its frames have no cache key.
std::unique_ptr<FrameSource> withFrameCache(std::unique_ptr<Scenario> scenario,
                                            std::shared_ptr<const FrameCache> cache);

}  // namespace gleanmer::scenarios
