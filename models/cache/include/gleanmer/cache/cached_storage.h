#pragma once
// CachedStorage: the golden model's ByteStorage policy (models/gmmap storage.h) over the Gaussian
// cache and its backing memory. RecordStore<CachedStorage> keeps the map's bytes where the chip
// keeps them (the cache lines and the global buffer behind them) and charges every model access
// its cycles.
//
// - read/write: GaussianCache::read/write for the current requester; the cycles are added to a
//   cycle accumulator the caller owns (the engine's local time), and the accumulator's value
//   before the access is the `now` of the access (BurstInfo::issue of its bursts).
// - peek/poke: GaussianCache::peek/poke (untimed debug accesses, no state change).
// - capacity: the backing memory's.
// - setRequester(id): whose counters the following accesses go to (one map, several engines).
// - flush(): writes every dirty line back (charged to the current requester and accumulator);
//   after it the backing memory holds the map's bytes.
// - untimed mode (UntimedScope): read/write act as peek/poke, for host-side work that goes through
//   the model interface (RecordStore loads, RTree::search, a Regressor run that is not chip
//   work): no cycles, no cache state change, no counters. GaussianMap's own inspection
//   (bounds/size/forEachGaussian) already reads through peek.

#include <cstdint>

#include "gleanmer/cache/gaussian_cache.h"
#include "gleanmer/gmmap/storage.h"

namespace gleanmer::cache {

class CachedStorage {
 public:
  // `accumulator` = nullptr: cycles go to an internal accumulator (cycles()).
  explicit CachedStorage(GaussianCache& cache, Cycles* accumulator = nullptr)
      : cache_(&cache), acc_(accumulator ? accumulator : &own_) {}
  CachedStorage(const CachedStorage&) = delete;
  CachedStorage& operator=(const CachedStorage&) = delete;

  std::uint32_t capacity() const { return cache_->capacity(); }
  void read(std::uint32_t off, void* dst, std::uint32_t n) {
    if (untimed_) return cache_->peek(off, dst, n);
    *acc_ += cache_->read(off, dst, n, who_, *acc_);
  }
  void write(std::uint32_t off, const void* src, std::uint32_t n) {
    if (untimed_) return cache_->poke(off, src, n);
    *acc_ += cache_->write(off, src, n, who_, *acc_);
  }
  void peek(std::uint32_t off, void* dst, std::uint32_t n) const { cache_->peek(off, dst, n); }
  void poke(std::uint32_t off, const void* src, std::uint32_t n) { cache_->poke(off, src, n); }

  void setRequester(RequesterId who) { who_ = who; }
  RequesterId requester() const { return who_; }
  // Requester and accumulator at once (an engine taking its turn at the shared cache).
  void bind(RequesterId who, Cycles* accumulator) {
    who_ = who;
    setCycleAccumulator(accumulator);
  }

  void setUntimed(bool on) { untimed_ = on; }
  bool untimed() const { return untimed_; }

  // The accumulator the cycles go to (nullptr: the internal one, whose value is kept).
  void setCycleAccumulator(Cycles* accumulator) { acc_ = accumulator ? accumulator : &own_; }
  Cycles cycles() const { return *acc_; }

  Cycles flush() {
    const Cycles t = cache_->flush(who_, *acc_);
    *acc_ += t;
    return t;
  }

  GaussianCache& cache() { return *cache_; }
  const GaussianCache& cache() const { return *cache_; }

 private:
  GaussianCache* cache_;
  Cycles own_ = 0;
  Cycles* acc_;
  RequesterId who_ = 0;
  bool untimed_ = false;
};

// Untimed model accesses for the scope's lifetime (restores the previous mode).
class UntimedScope {
 public:
  explicit UntimedScope(CachedStorage& storage) : s_(&storage), was_(storage.untimed()) {
    storage.setUntimed(true);
  }
  ~UntimedScope() { s_->setUntimed(was_); }
  UntimedScope(const UntimedScope&) = delete;
  UntimedScope& operator=(const UntimedScope&) = delete;

 private:
  CachedStorage* s_;
  bool was_;
};

static_assert(gmmap::ByteStorage<CachedStorage>);

}  // namespace gleanmer::cache
