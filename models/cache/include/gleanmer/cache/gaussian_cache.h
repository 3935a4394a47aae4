#pragma once
// GaussianCache: the Gaussian management engine's cache in front of the global buffer, as a
// kernel-free functional + timing model (docs/cache.md).
//
// - Geometry: capacity / line size / ways; sets = lines / ways, any positive count (the set of a
//   line is its line number modulo the sets); direct mapped (1 way) to fully associative.
// - Data lives in the lines: the backing memory is stale until a dirty line is written back
//   (eviction or flush()), so a cache bug gives wrong map bytes.
// - A miss fills the whole line from the backing memory as one burst; a dirty victim is first
//   written back as one burst. A free (invalid) way is always used before a victim is chosen
//   (lowest way first); then LRU or tree pseudo-LRU picks the victim.
// - Write-back or write-through; write-allocate or write-around (no-allocate).
// - Accesses that span lines are split into one access per line, in address order; counters
//   count those line accesses (hits/misses) and the caller's requests (reads/writes) separately.
// - Capacity 0 = no cache: every access is one burst at its own size (uncached_access = burst) or
//   one single-beat transaction per bus word it touches (single); counted as one miss.
// - Timing (docs/cache.md "Timing"): an access of n bytes costs
//     tag_latency + data_latency - 1 + sum over the lines it touches of ceil(words / banks)
//   where `words` are the data-array words of the line it touches (a phased, pipelined array:
//   the first group of words after tag + data latency, then one group per cycle). A miss adds, in
//   this order, the victim's array read (line words / banks) and write-back burst if it is dirty,
//   the fill burst and the fill's array write (line words / banks); a write-through adds the
//   write burst. Burst latencies are what the backing memory returns. The functions return the
//   cycles of the access; BurstInfo::issue tells the backing memory the requester-local time of
//   each burst (decision 0042).
// - peek/poke are untimed debug accesses that see the same bytes as read/write (cache first,
//   then memory) and never change the cache state or counters.
//
// The implementation finds a resident line through a host-side table indexed by line number
// (line -> slot), equivalent to comparing the tags of the line's set; the tags are kept for the
// victims. Hits are a table load, the replacement update and a memcpy (decision 0042).

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "gleanmer/cache/backing_memory.h"
#include "gleanmer/cache/cache_config.h"

namespace gleanmer::cache {

// Counters of one requester (or their sum). Line accesses: a request spanning k lines counts k
// hits/misses. Memory traffic: bursts and bytes between the cache and the backing memory caused
// by this requester's accesses (write-backs of victims are charged to the requester whose miss
// evicted them; flush() to the requester it names).
struct CacheCounters {
  std::uint64_t reads = 0;        // read requests
  std::uint64_t writes = 0;       // write requests
  std::uint64_t read_bytes = 0;   // bytes requested by reads
  std::uint64_t write_bytes = 0;  // bytes requested by writes
  std::uint64_t read_hits = 0;
  std::uint64_t read_misses = 0;
  std::uint64_t write_hits = 0;
  std::uint64_t write_misses = 0;
  std::uint64_t fills = 0;            // line fills (read bursts of line_bytes)
  std::uint64_t evictions = 0;        // valid lines replaced (clean or dirty)
  std::uint64_t write_backs = 0;      // dirty lines written back (evictions and flush)
  std::uint64_t write_throughs = 0;   // write bursts of the write-through policy
  std::uint64_t uncached_reads = 0;   // read bursts of a disabled cache
  std::uint64_t uncached_writes = 0;  // write bursts of a disabled cache or write-around misses
  std::uint64_t bytes_from_memory = 0;
  std::uint64_t bytes_to_memory = 0;
  std::uint64_t memory_cycles = 0;  // cycles of the bursts (part of `cycles`)
  std::uint64_t cycles = 0;         // all cycles charged to the accesses (hit latency + bursts)

  std::uint64_t hits() const { return read_hits + write_hits; }
  std::uint64_t misses() const { return read_misses + write_misses; }
  std::uint64_t accesses() const { return hits() + misses(); }
  // hits / accesses (0 when there were no accesses).
  double hitRate() const;
  double readHitRate() const;
  double writeHitRate() const;

  CacheCounters& operator+=(const CacheCounters& o);
  bool operator==(const CacheCounters&) const = default;
  template <class F>
  void forEach(F&& f) const {
    f("reads", reads), f("writes", writes), f("read_bytes", read_bytes);
    f("write_bytes", write_bytes), f("read_hits", read_hits), f("read_misses", read_misses);
    f("write_hits", write_hits), f("write_misses", write_misses), f("fills", fills);
    f("evictions", evictions), f("write_backs", write_backs), f("write_throughs", write_throughs);
    f("uncached_reads", uncached_reads), f("uncached_writes", uncached_writes);
    f("bytes_from_memory", bytes_from_memory), f("bytes_to_memory", bytes_to_memory);
    f("memory_cycles", memory_cycles), f("cycles", cycles);
  }
};

// Optional observer of line movements (tests, tracing). Called on the miss and flush paths only.
class CacheListener {
 public:
  virtual ~CacheListener() = default;
  virtual void onFill(std::uint32_t line_offset, RequesterId who) = 0;
  // A valid line leaves the cache to make room (dirty: it was written back first).
  virtual void onEvict(std::uint32_t line_offset, bool dirty, RequesterId who) = 0;
  // flush() wrote a dirty line back (the line stays valid, now clean).
  virtual void onFlush(std::uint32_t line_offset, RequesterId who) = 0;
};

class GaussianCache {
 public:
  // Validates `config` (CacheConfigError) and checks that the memory's capacity is a multiple of
  // the line size when the cache is enabled (CacheConfigError). Keeps a reference to `memory`.
  GaussianCache(const CacheConfig& config, BackingMemory& memory);
  GaussianCache(const GaussianCache&) = delete;
  GaussianCache& operator=(const GaussianCache&) = delete;

  const CacheConfig& config() const { return config_; }
  const CacheGeometry& geometry() const { return geo_; }
  bool enabled() const { return geo_.lines != 0; }
  BackingMemory& memory() { return *mem_; }
  const BackingMemory& memory() const { return *mem_; }
  std::uint32_t capacity() const { return mem_capacity_; }  // the backing memory's

  // Model accesses of n bytes at [off, off + n) by requester `who`, starting at requester-local
  // time `now` (used only for BurstInfo::issue). Return the cycles the access takes. n == 0 is a
  // no-op. A range beyond the memory's capacity throws std::out_of_range.
  Cycles read(std::uint32_t off, void* dst, std::uint32_t n, RequesterId who = 0, Cycles now = 0);
  Cycles write(std::uint32_t off, const void* src, std::uint32_t n, RequesterId who = 0,
               Cycles now = 0);

  // Debug accesses: untimed, uncounted, no state change. peek reads resident lines from the
  // cache and the rest from the memory; poke writes the memory and the resident lines (a clean
  // line stays clean: both copies get the bytes).
  void peek(std::uint32_t off, void* dst, std::uint32_t n) const;
  void poke(std::uint32_t off, const void* src, std::uint32_t n);

  // Writes every dirty line back (ascending slot order, one burst each); lines stay valid and
  // become clean. Charged to `who`. After flush() the memory holds every byte written.
  Cycles flush(RequesterId who = 0, Cycles now = 0);
  // Drops every line without writing it back (a reset; call flush() first to keep the data).
  void invalidate();

  // Inspection (tests, reports).
  bool contains(std::uint32_t off) const { return lookup(off >> geo_.line_shift) >= 0; }
  bool isDirty(std::uint32_t off) const;
  std::vector<std::uint32_t> residentLines() const;  // line offsets, ascending
  std::uint32_t residentLineCount() const;
  std::uint32_t dirtyLineCount() const;

  // Counters of one requester (all zero for an id never used), and their sum.
  const CacheCounters& counters(RequesterId who) const;
  CacheCounters total() const;
  // 1 + the highest requester id seen (ids below it have counters, maybe zero).
  RequesterId requesterCount() const { return static_cast<RequesterId>(counters_.size()); }
  void resetCounters();

  void setListener(CacheListener* listener) { listener_ = listener; }

 private:
  static constexpr std::uint32_t kNoLine = 0xffffffffu;

  std::int32_t lookup(std::uint32_t line) const {
    return line < line_slot_.size() ? line_slot_[line] : -1;
  }
  // The walk of a cached access [off, off + n) (n > 0) line by line: starts at the tag latency;
  // for each piece of one line (`take` bytes at `in_line` of `line`) calls
  // piece(line, in_line, take, slot, t) with the line's slot (-1 = not resident), then charges
  // the piece's data-array cycles. Returns t + data latency - 1 (the timing formula above).
  template <class Piece>
  Cycles walkLines(std::uint32_t off, std::uint32_t n, Piece&& piece);
  CacheCounters& countersFor(RequesterId who) {
    if (who < counters_.size()) return counters_[who];
    return growCounters(who);
  }
  CacheCounters& growCounters(RequesterId who);
  void checkRange(std::uint32_t off, std::uint32_t n, const char* what) const {
    if (static_cast<std::uint64_t>(off) + n > mem_capacity_) rangeError(off, n, what);
  }
  [[noreturn]] void rangeError(std::uint32_t off, std::uint32_t n, const char* what) const;

  // Replacement update for an access to `slot`. Repeating the last access changes nothing in
  // either policy (the line is already the most recent), so it is skipped.
  void touch(std::int32_t slot) {
    if (slot == last_slot_) return;
    touchAlways(slot);
  }
  void touchAlways(std::int32_t slot);
  // Miss: picks the way, writes back / evicts the victim, fills `line`; returns the slot. Adds the
  // burst cycles to t (`now + t` is the issue time of the next burst).
  std::int32_t allocate(std::uint32_t line, RequesterId who, CacheCounters& c, Cycles now,
                        Cycles& t);
  std::uint32_t victimWay(std::uint32_t set) const;
  bool plruBit(std::uint32_t set, std::uint32_t node) const {
    return plru_words_ ? ((plru_word_[set] >> node) & 1u) != 0
                       : plru_[static_cast<std::size_t>(set) * plru_nodes_ + node] != 0;
  }
  Cycles memWrite(std::uint32_t off, const void* src, std::uint32_t n, RequesterId who,
                  Cycles issue, BurstKind kind, CacheCounters& c);
  Cycles memRead(std::uint32_t off, void* dst, std::uint32_t n, RequesterId who, Cycles issue,
                 BurstKind kind, CacheCounters& c);
  // A disabled cache's access: one burst, or one single-beat transaction per bus word.
  Cycles uncachedRead(std::uint32_t off, std::uint8_t* dst, std::uint32_t n, RequesterId who,
                      Cycles now, CacheCounters& c);
  Cycles uncachedWrite(std::uint32_t off, const std::uint8_t* src, std::uint32_t n, RequesterId who,
                       Cycles now, CacheCounters& c);

  CacheConfig config_;
  CacheGeometry geo_;
  BackingMemory* mem_;
  std::uint32_t mem_capacity_ = 0;
  std::uint32_t line_mask_ = 0;
  Cycles line_array_cycles_ = 0;  // a whole line into or out of the data array
  std::uint32_t plru_nodes_ = 0;  // internal nodes per set (pow2ceil(ways) - 1)
  std::uint32_t plru_leaves_ = 1;

  std::vector<std::uint8_t> data_;       // lines * line_bytes
  std::vector<std::uint32_t> tag_;       // line number per slot (kNoLine = invalid)
  std::vector<std::uint8_t> dirty_;      // per slot
  std::vector<std::uint32_t> slot_set_;  // set of each slot
  std::vector<std::uint32_t> slot_way_;  // way of each slot
  std::vector<std::uint32_t> filled_;    // per set: ways [0, filled) have been filled
  std::vector<std::uint64_t> stamp_;     // LRU: last access tick per slot
  // Tree PLRU node bits (0 = victim on the left, 1 = right). Trees of <= 64 nodes (<= 64 ways):
  // one word per set, updated with a per-way mask; larger trees: one byte per node.
  bool plru_words_ = false;
  std::vector<std::uint64_t> plru_word_;       // per set
  std::vector<std::uint64_t> plru_path_mask_;  // per way: the nodes on its root-to-leaf path
  std::vector<std::uint64_t> plru_path_bits_;  // per way: their values after an access
  std::vector<std::uint8_t> plru_;             // sets * plru_nodes_
  std::vector<std::int32_t> line_slot_;        // line number -> slot, -1 = not resident
  std::uint64_t tick_ = 0;
  std::int32_t last_slot_ = -1;

  std::vector<CacheCounters> counters_;
  CacheListener* listener_ = nullptr;
};

// ---------------------------------------------------------------------------------------------
// The hit path, inline.

template <class Piece>
inline Cycles GaussianCache::walkLines(std::uint32_t off, std::uint32_t n, Piece&& piece) {
  Cycles t = config_.tag_latency_cycles;
  std::uint32_t line = off >> geo_.line_shift;
  std::uint32_t in_line = off & line_mask_;
  for (;;) {
    const std::uint32_t room = geo_.line_bytes - in_line;
    const std::uint32_t take = n < room ? n : room;
    const std::int32_t slot = lookup(line);
    piece(line, in_line, take, slot, t);
    t += arrayCycles(geo_, in_line, take);
    n -= take;
    if (n == 0) break;
    ++line;
    in_line = 0;
  }
  // Every piece charged at least one group, so t >= 1: the first group's cycle is in the data
  // latency.
  return t + config_.data_latency_cycles - 1;
}

inline Cycles GaussianCache::read(std::uint32_t off, void* dst, std::uint32_t n, RequesterId who,
                                  Cycles now) {
  if (n == 0) return 0;
  checkRange(off, n, "read");
  CacheCounters& c = countersFor(who);
  c.reads += 1;
  c.read_bytes += n;
  auto* out = static_cast<std::uint8_t*>(dst);
  if (geo_.lines == 0) {
    c.read_misses += 1;
    const Cycles t = uncachedRead(off, out, n, who, now, c);
    c.cycles += t;
    return t;
  }
  const Cycles total = walkLines(
      off, n,
      [&](std::uint32_t line, std::uint32_t in_line, std::uint32_t take, std::int32_t slot,
          Cycles& t) {
        if (slot >= 0) {
          c.read_hits += 1;
          touch(slot);
        } else {
          c.read_misses += 1;
          slot = allocate(line, who, c, now, t);
        }
        std::memcpy(out,
                    data_.data() + (static_cast<std::size_t>(slot) << geo_.line_shift) + in_line,
                    take);
        out += take;
      });
  c.cycles += total;
  return total;
}

inline Cycles GaussianCache::write(std::uint32_t off, const void* src, std::uint32_t n,
                                   RequesterId who, Cycles now) {
  if (n == 0) return 0;
  checkRange(off, n, "write");
  CacheCounters& c = countersFor(who);
  c.writes += 1;
  c.write_bytes += n;
  const auto* in = static_cast<const std::uint8_t*>(src);
  if (geo_.lines == 0) {
    c.write_misses += 1;
    const Cycles t = uncachedWrite(off, in, n, who, now, c);
    c.cycles += t;
    return t;
  }
  const bool write_back = config_.write_policy == WritePolicy::kWriteBack;
  const Cycles total = walkLines(
      off, n,
      [&](std::uint32_t line, std::uint32_t in_line, std::uint32_t take, std::int32_t slot,
          Cycles& t) {
        if (slot >= 0) {
          c.write_hits += 1;
          touch(slot);
        } else {
          c.write_misses += 1;
          if (config_.write_allocate) {
            slot = allocate(line, who, c, now, t);
          } else {
            t += memWrite((line << geo_.line_shift) + in_line, in, take, who, now + t,
                          BurstKind::kUncachedWrite, c);
          }
        }
        if (slot >= 0) {
          std::memcpy(data_.data() + (static_cast<std::size_t>(slot) << geo_.line_shift) + in_line,
                      in, take);
          if (write_back) {
            dirty_[static_cast<std::size_t>(slot)] = 1;
          } else {
            t += memWrite((line << geo_.line_shift) + in_line, in, take, who, now + t,
                          BurstKind::kWriteThrough, c);
          }
        }
        in += take;
      });
  c.cycles += total;
  return total;
}

}  // namespace gleanmer::cache
