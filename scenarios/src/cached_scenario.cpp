#include "gleanmer/scenarios/cached_scenario.h"

#include <spdlog/spdlog.h>

#include <mutex>
#include <stdexcept>

namespace gleanmer::scenarios {

namespace {

std::atomic<long long> g_rendered{0};
std::atomic<long long> g_from_cache{0};
std::mutex g_dir_mutex;
std::string g_dir;

}  // namespace

FrameCacheTally frameCacheTally() {
  FrameCacheTally t;
  t.rendered = g_rendered.load();
  t.from_cache = g_from_cache.load();
  const std::lock_guard<std::mutex> lock(g_dir_mutex);
  t.dir = g_dir;
  return t;
}

CachedScenario::CachedScenario(std::unique_ptr<Scenario> scenario,
                               std::shared_ptr<const FrameCache> cache)
    : scenario_(std::move(scenario)), cache_(std::move(cache)) {
  const auto key = scenario_->frameCacheKey();
  if (!key) throw std::invalid_argument("CachedScenario: the scenario has no frame-cache key");
  key_ = *key;
  const std::lock_guard<std::mutex> lock(g_dir_mutex);
  g_dir = cache_->dir().string();
}

CachedScenario::~CachedScenario() {
  {
    const std::lock_guard<std::mutex> lock(queue_mutex_);
    stop_ = true;
  }
  queue_changed_.notify_all();
  if (writer_.joinable()) writer_.join();  // the writer empties the queue first
  const long long r = rendered_.load();
  const long long c = from_cache_.load();
  if (r + c > 0) {
    spdlog::info("frames: {} rendered, {} from the cache ({})", r, c, cache_->dir().string());
  }
}

Frame CachedScenario::frame(int index) const {
  Frame f;
  f.index = index;
  f.pose = scenario_->pose(index);  // checks the index
  f.timestamp_s = scenario_->timestamp(index);
  auto hit = cache_->load(key_, index);
  if (!hit) {
    // Another process (a sweep point next to this one) may be rendering this frame: wait for
    // it, then look again.
    FrameCache::FillLock lock = cache_->lockForFill(key_, index);
    hit = cache_->load(key_, index);
    if (!hit) {
      f.depth = scenario_->renderer().render(f.pose, index);
      storeLater(PendingStore{std::move(lock), index, f.depth});
      ++rendered_;
      ++g_rendered;
      return f;
    }
  }
  f.depth = std::move(*hit);
  ++from_cache_;
  ++g_from_cache;
  return f;
}

void CachedScenario::storeLater(PendingStore job) const {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  if (!writer_.joinable()) {
    writer_ = std::thread([this] { writeStores(); });
  }
  queue_changed_.wait(lock, [this] { return queue_.size() < kMaxPending; });
  queue_.push_back(std::move(job));
  queue_changed_.notify_all();
}

void CachedScenario::flush() const {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  queue_changed_.wait(lock, [this] { return queue_.empty() && !writing_; });
}

void CachedScenario::writeStores() const {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  for (;;) {
    queue_changed_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopped, nothing left to write
    {
      const PendingStore job = std::move(queue_.front());
      queue_.pop_front();
      writing_ = true;
      queue_changed_.notify_all();
      lock.unlock();
      cache_->store(key_, job.index, job.image);
    }  // releases the fill lock now that the entry is in place
    lock.lock();
    writing_ = false;
    queue_changed_.notify_all();
  }
}

std::unique_ptr<FrameSource> withFrameCache(std::unique_ptr<Scenario> scenario,
                                            std::shared_ptr<const FrameCache> cache) {
  if (!scenario->frameCacheKey()) return scenario;
  return std::make_unique<CachedScenario>(std::move(scenario), std::move(cache));
}

}  // namespace gleanmer::scenarios
