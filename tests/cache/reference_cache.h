#pragma once
// An independent reference model of the Gaussian cache, written straight from the definition in
// docs/cache.md and kept deliberately naive (no tables, no fast paths): each set is a vector of
// ways plus, for LRU, a recency list of way numbers (front = most recent), for tree PLRU a map
// from the leaf range [lo, hi) of each tree node to its bit. The data of every line is a
// std::vector. Backing memory is a plain byte vector; burst latencies come from a cost function.
//
// Definition (the model under test must agree event by event):
// - set of a line = line number mod sets; an access is split into one access per line touched,
//   in address order. An access costs tag latency + data latency - 1 + for each line touched
//   the data-array words it touches (word = data_width_bytes, counted one by one) divided by
//   banks, rounded up. A line moved into or out of the data array (fill, dirty victim, flush)
//   costs line words / banks.
// - miss: if the set has a way that was never filled, the lowest such way; else the victim
//   (LRU: least recent; PLRU: follow the node bits from the root, 1 = right half, but a half
//   without ways is never chosen). A dirty victim is written back (one burst of a line) before
//   the fill (one burst of a line).
// - access to a way: LRU moves it to the front; PLRU sets every node on the root-to-leaf path to
//   point to the other half.
// - write hit: the line takes the bytes; write-back marks it dirty, write-through writes the
//   bytes of that line to memory (one burst). write miss: allocate = as a read miss then as a
//   hit; no-allocate = the bytes of that line go to memory (one burst), nothing is installed.
// - capacity 0: each access is one burst of its own size (uncached_access burst) or one burst
//   per bus word it touches (single), counted as one miss.

#include <cstdint>
#include <cstring>
#include <functional>
#include <list>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "gleanmer/cache/gaussian_cache.h"

namespace gleanmer::cache::testing {

struct RefEvent {
  enum Kind { kFill, kEvict, kFlush } kind;
  std::uint32_t line_offset;
  bool dirty;  // kEvict only
  RequesterId who;
  bool operator==(const RefEvent&) const = default;
};

class ReferenceCache {
 public:
  using CostFn = std::function<Cycles(std::uint32_t off, std::uint32_t n, bool write)>;

  ReferenceCache(const CacheConfig& cfg, std::uint32_t memory_bytes, CostFn cost,
                 std::uint32_t bus_width_bytes = 8)
      : cfg_(cfg), memory_(memory_bytes, 0), cost_(std::move(cost)), bus_(bus_width_bytes) {
    lines_ = cfg.capacity_bytes / cfg.line_bytes;
    if (lines_ > 0) {
      ways_ = cfg.ways == kFullyAssociative ? lines_ : cfg.ways;
      sets_.resize(lines_ / ways_);
      for (Set& s : sets_)
        s.ways.resize(ways_);
    }
  }

  Cycles read(std::uint32_t off, std::uint8_t* dst, std::uint32_t n, RequesterId who) {
    CacheCounters& c = counter(who);
    c.reads++, c.read_bytes += n;
    if (lines_ == 0) {
      c.read_misses++;
      std::memcpy(dst, memory_.data() + off, n);
      return uncached(c, off, n, false, &CacheCounters::uncached_reads);
    }
    Cycles t = cfg_.tag_latency_cycles;
    forEachPiece(off, n,
                 [&](std::uint32_t line, std::uint32_t at, std::uint32_t len, std::uint32_t done) {
                   Line* l = find(line);
                   if (l) {
                     c.read_hits++;
                   } else {
                     c.read_misses++;
                     l = install(line, who, c, t);
                   }
                   std::memcpy(dst + done, l->data.data() + at, len);
                   t += groups(at, len);
                 });
    t = t + cfg_.data_latency_cycles - 1;
    c.cycles += t;
    return t;
  }

  Cycles write(std::uint32_t off, const std::uint8_t* src, std::uint32_t n, RequesterId who) {
    CacheCounters& c = counter(who);
    c.writes++, c.write_bytes += n;
    if (lines_ == 0) {
      c.write_misses++;
      std::memcpy(memory_.data() + off, src, n);
      return uncached(c, off, n, true, &CacheCounters::uncached_writes);
    }
    Cycles t = cfg_.tag_latency_cycles;
    forEachPiece(off, n,
                 [&](std::uint32_t line, std::uint32_t at, std::uint32_t len, std::uint32_t done) {
                   const std::uint32_t piece = line * cfg_.line_bytes + at;
                   Line* l = find(line);
                   if (l) {
                     c.write_hits++;
                   } else {
                     c.write_misses++;
                     if (cfg_.write_allocate) {
                       l = install(line, who, c, t);
                     } else {
                       std::memcpy(memory_.data() + piece, src + done, len);
                       t += burstNoCycles(c, piece, len, true, &CacheCounters::uncached_writes);
                       t += groups(at, len);
                       return;
                     }
                   }
                   std::memcpy(l->data.data() + at, src + done, len);
                   if (cfg_.write_policy == WritePolicy::kWriteBack) {
                     l->dirty = true;
                   } else {
                     std::memcpy(memory_.data() + piece, src + done, len);
                     t += burstNoCycles(c, piece, len, true, &CacheCounters::write_throughs);
                   }
                   t += groups(at, len);
                 });
    t = t + cfg_.data_latency_cycles - 1;
    c.cycles += t;
    return t;
  }

  Cycles flush(RequesterId who) {
    CacheCounters& c = counter(who);
    Cycles t = 0;
    for (Set& s : sets_) {
      for (std::optional<Line>& w : s.ways) {
        if (w && w->dirty) {
          const std::uint32_t off = w->line * cfg_.line_bytes;
          std::memcpy(memory_.data() + off, w->data.data(), cfg_.line_bytes);
          t += groups(0, cfg_.line_bytes);
          t += burstNoCycles(c, off, cfg_.line_bytes, true, &CacheCounters::write_backs);
          w->dirty = false;
          events_.push_back({RefEvent::kFlush, off, false, who});
        }
      }
    }
    c.cycles += t;
    return t;
  }

  // The bytes a debug read sees.
  std::uint8_t byteAt(std::uint32_t off) const {
    if (lines_ > 0) {
      const std::uint32_t line = off / cfg_.line_bytes;
      const Set& s = sets_[line % sets_.size()];
      for (const std::optional<Line>& w : s.ways) {
        if (w && w->line == line) return w->data[off % cfg_.line_bytes];
      }
    }
    return memory_[off];
  }
  void poke(std::uint32_t off, const std::uint8_t* src, std::uint32_t n) {
    for (std::uint32_t i = 0; i < n; ++i) {
      memory_[off + i] = src[i];
      if (lines_ == 0) continue;
      const std::uint32_t line = (off + i) / cfg_.line_bytes;
      Set& s = sets_[line % sets_.size()];
      for (std::optional<Line>& w : s.ways) {
        if (w && w->line == line) w->data[(off + i) % cfg_.line_bytes] = src[i];
      }
    }
  }

  std::vector<std::uint32_t> residentLines() const {
    std::vector<std::uint32_t> out;
    for (const Set& s : sets_) {
      for (const std::optional<Line>& w : s.ways) {
        if (w) out.push_back(w->line * cfg_.line_bytes);
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  std::uint32_t dirtyLines() const {
    std::uint32_t d = 0;
    for (const Set& s : sets_) {
      for (const std::optional<Line>& w : s.ways) {
        if (w && w->dirty) ++d;
      }
    }
    return d;
  }

  const std::vector<std::uint8_t>& memory() const { return memory_; }
  const CacheCounters& counters(RequesterId who) { return counter(who); }
  std::vector<RefEvent>& events() { return events_; }

 private:
  struct Line {
    std::uint32_t line;
    bool dirty;
    std::vector<std::uint8_t> data;
  };
  struct Set {
    std::vector<std::optional<Line>> ways;
    std::list<std::uint32_t> recency;                              // LRU, front = most recent
    std::map<std::pair<std::uint32_t, std::uint32_t>, bool> bits;  // PLRU, true = right half
  };

  CacheCounters& counter(RequesterId who) {
    if (counters_.size() <= who) counters_.resize(who + 1);
    return counters_[who];
  }

  // Data-array cycles of the bytes [at, at + len) of a line: its words counted one by one.
  Cycles groups(std::uint32_t at, std::uint32_t len) const {
    std::uint32_t words = 0;
    for (std::uint32_t w = at / cfg_.data_width_bytes; w * cfg_.data_width_bytes < at + len; ++w)
      ++words;
    return (words + cfg_.banks - 1) / cfg_.banks;
  }

  Cycles uncached(CacheCounters& c, std::uint32_t off, std::uint32_t n, bool write,
                  std::uint64_t CacheCounters::*kind) {
    Cycles t = 0;
    if (cfg_.uncached_access == UncachedAccess::kBurst) {
      t = burstNoCycles(c, off, n, write, kind);
    } else {
      for (std::uint32_t pos = off; pos < off + n;) {
        const std::uint32_t word_end = (pos / bus_ + 1) * bus_;
        const std::uint32_t len = std::min(off + n, word_end) - pos;
        t += burstNoCycles(c, pos, len, write, kind);
        pos += len;
      }
    }
    c.cycles += t;
    return t;
  }
  Cycles burstNoCycles(CacheCounters& c, std::uint32_t off, std::uint32_t n, bool write,
                       std::uint64_t CacheCounters::*kind) {
    const Cycles t = cost_(off, n, write);
    c.*kind += 1;
    (write ? c.bytes_to_memory : c.bytes_from_memory) += n;
    c.memory_cycles += t;
    return t;
  }

  template <class F>
  void forEachPiece(std::uint32_t off, std::uint32_t n, F&& f) {
    std::uint32_t done = 0;
    while (done < n) {
      const std::uint32_t pos = off + done;
      const std::uint32_t at = pos % cfg_.line_bytes;
      const std::uint32_t len = std::min(n - done, cfg_.line_bytes - at);
      f(pos / cfg_.line_bytes, at, len, done);
      done += len;
    }
  }

  std::uint32_t pow2Leaves() const {
    std::uint32_t p = 1;
    while (p < ways_)
      p *= 2;
    return p;
  }

  void used(Set& s, std::uint32_t way) {
    if (cfg_.replacement == Replacement::kLru) {
      s.recency.remove(way);
      s.recency.push_front(way);
      return;
    }
    std::uint32_t lo = 0, hi = pow2Leaves();
    while (hi - lo > 1) {
      const std::uint32_t mid = lo + (hi - lo) / 2;
      const bool in_left = way < mid;
      s.bits[{lo, hi}] = in_left;  // point to the other half
      (in_left ? hi : lo) = mid;
    }
  }

  std::uint32_t victim(Set& s) {
    if (cfg_.replacement == Replacement::kLru) return s.recency.back();
    std::uint32_t lo = 0, hi = pow2Leaves();
    while (hi - lo > 1) {
      const std::uint32_t mid = lo + (hi - lo) / 2;
      const bool right = s.bits[{lo, hi}] && mid < ways_;
      (right ? lo : hi) = mid;
    }
    return lo;
  }

  Line* find(std::uint32_t line) {
    Set& s = sets_[line % sets_.size()];
    for (std::uint32_t w = 0; w < ways_; ++w) {
      if (s.ways[w] && s.ways[w]->line == line) {
        used(s, w);
        return &*s.ways[w];
      }
    }
    return nullptr;
  }

  Line* install(std::uint32_t line, RequesterId who, CacheCounters& c, Cycles& t) {
    Set& s = sets_[line % sets_.size()];
    std::optional<std::uint32_t> way;
    for (std::uint32_t w = 0; w < ways_ && !way; ++w) {
      if (!s.ways[w]) way = w;
    }
    if (!way) {
      way = victim(s);
      Line& v = *s.ways[*way];
      const std::uint32_t voff = v.line * cfg_.line_bytes;
      if (v.dirty) {
        std::memcpy(memory_.data() + voff, v.data.data(), cfg_.line_bytes);
        t += groups(0, cfg_.line_bytes);
        t += burstNoCycles(c, voff, cfg_.line_bytes, true, &CacheCounters::write_backs);
      }
      c.evictions++;
      events_.push_back({RefEvent::kEvict, voff, v.dirty, who});
    }
    const std::uint32_t off = line * cfg_.line_bytes;
    Line fresh{
        line, false,
        std::vector<std::uint8_t>(memory_.begin() + off, memory_.begin() + off + cfg_.line_bytes)};
    t += burstNoCycles(c, off, cfg_.line_bytes, false, &CacheCounters::fills);
    t += groups(0, cfg_.line_bytes);
    s.ways[*way] = std::move(fresh);
    events_.push_back({RefEvent::kFill, off, false, who});
    used(s, *way);
    return &*s.ways[*way];
  }

  CacheConfig cfg_;
  std::uint32_t lines_ = 0;
  std::uint32_t ways_ = 0;
  std::vector<Set> sets_;
  std::vector<std::uint8_t> memory_;
  CostFn cost_;
  std::uint32_t bus_;
  std::vector<CacheCounters> counters_;
  std::vector<RefEvent> events_;
};

// Records the model's events in the reference's vocabulary.
class EventRecorder : public CacheListener {
 public:
  void onFill(std::uint32_t off, RequesterId who) override {
    events.push_back({RefEvent::kFill, off, false, who});
  }
  void onEvict(std::uint32_t off, bool dirty, RequesterId who) override {
    events.push_back({RefEvent::kEvict, off, dirty, who});
  }
  void onFlush(std::uint32_t off, RequesterId who) override {
    events.push_back({RefEvent::kFlush, off, false, who});
  }
  std::vector<RefEvent> events;
};

}  // namespace gleanmer::cache::testing
