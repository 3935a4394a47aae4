#include "gleanmer/scenarios/prefetch_source.h"

#include <algorithm>

namespace gleanmer::scenarios {

int PrefetchSource::defaultWorkers() {
  return std::thread::hardware_concurrency() >= 2 ? 2 : 1;
}

PrefetchSource::PrefetchSource(std::unique_ptr<FrameSource> inner, int ahead, int workers)
    : inner_(std::move(inner)) {
  const int n = workers > 0 ? workers : defaultWorkers();
  ahead_ = std::max({1, ahead, n});
  limit_ = std::min(ahead_, inner_->frameCount());
  for (int i = 0; i < n; ++i)
    workers_.emplace_back([this] { work(); });
}

PrefetchSource::~PrefetchSource() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  for (std::thread& w : workers_)
    w.join();
}

void PrefetchSource::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stop_ || cursor_ < limit_; });
    if (stop_) return;
    const int index = cursor_++;
    if (ready_.count(index) || busy_.count(index)) continue;
    busy_.insert(index);
    lock.unlock();
    Frame f;
    bool ok = true;
    try {
      f = inner_->frame(index);
    } catch (...) {
      ok = false;  // the caller computes this frame itself and gets the error
    }
    lock.lock();
    busy_.erase(index);
    if (ok && index < limit_ + ahead_) ready_.emplace(index, std::move(f));
    changed_.notify_all();
  }
}

Frame PrefetchSource::frame(int index) const {
  std::unique_lock<std::mutex> lock(mutex_);
  // Keep the window [index, index + ahead] and move the workers to it.
  for (auto it = ready_.begin(); it != ready_.end();) {
    it = (it->first < index || it->first > index + ahead_) ? ready_.erase(it) : std::next(it);
  }
  const int last = std::min(index + 1 + ahead_, inner_->frameCount());
  if (cursor_ <= index || cursor_ > last) cursor_ = index + 1;
  limit_ = last;
  changed_.notify_all();
  changed_.wait(lock, [&] { return busy_.count(index) == 0; });
  const auto it = ready_.find(index);
  if (it != ready_.end()) {
    Frame f = std::move(it->second);
    ready_.erase(it);
    return f;
  }
  lock.unlock();
  return inner_->frame(index);  // not prefetched (first frame, a jump, or an error)
}

std::unique_ptr<FrameSource> prefetch(std::unique_ptr<FrameSource> src, int ahead, int workers) {
  return std::make_unique<PrefetchSource>(std::move(src), ahead, workers);
}

}  // namespace gleanmer::scenarios
