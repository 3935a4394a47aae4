// Hand-worked traces: tree PLRU victims (4 ways and 3 ways), write-back / write-through /
// write-around burst sequences and cycles, no cache, line splitting, debug accesses, burst issue
// times, per-requester attribution, errors. Timing: HostBackingMemory defaults (8-byte bus,
// 1-cycle address phase, 1-cycle latency): a 16-byte aligned line burst = 1 + 2 beats + 1 = 4.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "gleanmer/cache/gaussian_cache.h"
#include "reference_cache.h"

namespace gc = gleanmer::cache;
using gc::testing::RefEvent;

namespace {

struct Burst {
  gc::BurstKind kind;
  std::uint32_t off;
  std::uint32_t n;
  gc::RequesterId who;
  gc::Cycles issue;
  bool operator==(const Burst&) const = default;
};

std::ostream& operator<<(std::ostream& os, const Burst& b) {
  return os << gc::burstKindName(b.kind) << "@" << b.off << "+" << b.n << " who " << b.who << " t "
            << b.issue;
}

// The hand-worked timings below use a bus of 8-byte beats with an address phase and a latency
// of 1 cycle and no arbitration or response cycles: a burst of b beats costs 1 + b + 1.
gc::HostMemoryTiming plainBus() {
  gc::HostMemoryTiming t;
  t.arbitration_cycles = 0;
  t.response_cycles = 0;
  return t;
}

// A host memory that logs every burst (and can be told to fail).
class LoggingMemory final : public gc::BackingMemory {
 public:
  explicit LoggingMemory(std::uint32_t bytes) : mem(bytes, plainBus()) {}
  std::uint32_t capacity() const override { return mem.capacity(); }
  std::uint32_t busWidthBytes() const override { return mem.busWidthBytes(); }
  gc::Cycles readBurst(std::uint32_t off, void* dst, std::uint32_t n,
                       const gc::BurstInfo& info) override {
    if (fail_reads) throw std::runtime_error("bus error");
    log.push_back({info.kind, off, n, info.requester, info.issue});
    return mem.readBurst(off, dst, n, info);
  }
  gc::Cycles writeBurst(std::uint32_t off, const void* src, std::uint32_t n,
                        const gc::BurstInfo& info) override {
    log.push_back({info.kind, off, n, info.requester, info.issue});
    return mem.writeBurst(off, src, n, info);
  }
  void peek(std::uint32_t off, void* dst, std::uint32_t n) const override { mem.peek(off, dst, n); }
  void poke(std::uint32_t off, const void* src, std::uint32_t n) override { mem.poke(off, src, n); }
  std::uint32_t word(std::uint32_t off) const {
    std::uint32_t v;
    mem.peek(off, &v, 4);
    return v;
  }
  gc::HostBackingMemory mem;
  std::vector<Burst> log;
  bool fail_reads = false;
};

// A cache whose data-array word is the whole line and whose access costs the tag cycle only
// (data latency 0): an access costs 1 + 1 per further line it touches, a line moved into or out
// of the data array 1 cycle.
gc::CacheConfig smallCache(std::uint32_t capacity, std::uint32_t line, std::uint32_t ways) {
  gc::CacheConfig c;
  c.capacity_bytes = capacity;
  c.line_bytes = line;
  c.ways = ways;
  c.data_width_bytes = line;
  c.tag_latency_cycles = 1;
  c.data_latency_cycles = 0;
  return c;
}

std::vector<std::uint32_t> victims(const gc::testing::EventRecorder& rec) {
  std::vector<std::uint32_t> v;
  for (const RefEvent& e : rec.events) {
    if (e.kind == RefEvent::kEvict) v.push_back(e.line_offset);
  }
  return v;
}

// One set of 4 ways (16-byte lines). Lines A..G at 0, 16, ..., 96. After filling A B C D (ways
// 0..3) and touching B, A, C, the tree bits are root -> left, node(0,1) -> B, node(2,3) -> D:
//   E evicts B (LRU would evict D); E lands in way 1: root -> right, node(0,1) -> A.
//   F: root right, node(2,3) -> D: evicts D; F in way 3: root -> left, node(2,3) -> C.
//   G: root left, node(0,1) -> A: evicts A.
// LRU on the same trace evicts D, B, A.
TEST(TreePlru, FourWayHandWorkedTrace) {
  for (const gc::Replacement r : {gc::Replacement::kTreePlru, gc::Replacement::kLru}) {
    gc::CacheConfig cfg = smallCache(64, 16, 4);
    cfg.replacement = r;
    gc::HostBackingMemory mem(1024);
    gc::GaussianCache cache(cfg, mem);
    gc::testing::EventRecorder rec;
    cache.setListener(&rec);
    std::uint8_t b[4];
    for (std::uint32_t line : {0u, 1u, 2u, 3u, 1u, 0u, 2u, 4u, 5u, 6u})
      cache.read(line * 16, b, 4);
    const std::vector<std::uint32_t> want = r == gc::Replacement::kTreePlru
                                                ? std::vector<std::uint32_t>{16, 48, 0}
                                                : std::vector<std::uint32_t>{48, 16, 0};
    EXPECT_EQ(victims(rec), want) << gc::replacementName(r);
    EXPECT_EQ(cache.counters(0).read_hits, 3u);
    EXPECT_EQ(cache.counters(0).read_misses, 7u);
  }
}

// Three ways: the tree has 4 leaves, leaf 3 does not exist. Fill A B C (ways 0, 1, 2): root ->
// left, node(0,1) -> A, node(2,3) -> leaf 3 (absent). D evicts A (way 0: root -> right). E: root
// right, node(2,3) points to the absent leaf, so way 2: evicts C (way 2: root -> left). F: root
// left, node(0,1) -> B (D's access pointed it away from way 0): evicts B. LRU evicts A, B, C.
TEST(TreePlru, ThreeWaysSkipTheMissingLeaf) {
  for (const gc::Replacement r : {gc::Replacement::kTreePlru, gc::Replacement::kLru}) {
    gc::CacheConfig cfg = smallCache(48, 16, 3);
    cfg.replacement = r;
    gc::HostBackingMemory mem(1024);
    gc::GaussianCache cache(cfg, mem);
    gc::testing::EventRecorder rec;
    cache.setListener(&rec);
    std::uint8_t b[1];
    for (std::uint32_t line : {0u, 1u, 2u, 3u, 4u, 5u})
      cache.read(line * 16, b, 1);
    const std::vector<std::uint32_t> want = r == gc::Replacement::kTreePlru
                                                ? std::vector<std::uint32_t>{0, 32, 16}
                                                : std::vector<std::uint32_t>{0, 16, 32};
    EXPECT_EQ(victims(rec), want) << gc::replacementName(r);
  }
}

// Direct mapped, 2 sets of 16-byte lines. Lines 0 and 32 share set 0.
TEST(WritePolicies, WriteBackKeepsTheMemoryStaleUntilEvictionOrFlush) {
  LoggingMemory mem(256);
  gc::GaussianCache cache(smallCache(32, 16, 1), mem);
  const std::uint32_t v = 0xdeadbeef;
  std::uint32_t got = 0;
  EXPECT_EQ(cache.write(0, &v, 4, 0, 100), 1u + 4u + 1u);  // miss: lookup + fill + array write
  EXPECT_EQ(mem.word(0), 0u);                              // stale
  EXPECT_TRUE(cache.isDirty(0));
  EXPECT_EQ(cache.read(0, &got, 4, 0, 105), 1u);  // hit
  EXPECT_EQ(got, v);
  cache.peek(0, &got, 4);
  EXPECT_EQ(got, v);  // the debug view sees the line
  // lookup + (victim array read + write-back) + (fill + array write)
  EXPECT_EQ(cache.read(32, &got, 4, 0, 106), 1u + (1u + 4u) + (4u + 1u));
  EXPECT_EQ(mem.word(0), v);
  EXPECT_FALSE(cache.contains(0));
  EXPECT_EQ(cache.write(16, &v, 4, 0, 117), 6u);
  EXPECT_EQ(mem.word(16), 0u);
  EXPECT_EQ(cache.flush(0, 123), 1u + 4u);  // array read + write-back
  EXPECT_EQ(mem.word(16), v);
  EXPECT_TRUE(cache.contains(16));
  EXPECT_FALSE(cache.isDirty(16));
  EXPECT_EQ(cache.flush(0, 128), 0u);  // nothing dirty any more
  using K = gc::BurstKind;
  const std::vector<Burst> want = {
      {K::kFill, 0, 16, 0, 101},  {K::kWriteBack, 0, 16, 0, 108},  {K::kFill, 32, 16, 0, 112},
      {K::kFill, 16, 16, 0, 118}, {K::kWriteBack, 16, 16, 0, 124},
  };
  EXPECT_EQ(mem.log, want);
  const gc::CacheCounters& c = cache.counters(0);
  EXPECT_EQ(c.write_misses, 2u);
  EXPECT_EQ(c.read_hits, 1u);
  EXPECT_EQ(c.read_misses, 1u);
  EXPECT_EQ(c.fills, 3u);
  EXPECT_EQ(c.evictions, 1u);
  EXPECT_EQ(c.write_backs, 2u);
  EXPECT_EQ(c.bytes_from_memory, 48u);
  EXPECT_EQ(c.bytes_to_memory, 32u);
  EXPECT_EQ(c.cycles, 6u + 1u + 11u + 6u + 5u);
  EXPECT_EQ(c.memory_cycles, 5u * 4u);
}

TEST(WritePolicies, WriteThroughWritesEveryWriteAndNeverWritesBack) {
  LoggingMemory mem(256);
  gc::CacheConfig cfg = smallCache(32, 16, 1);
  cfg.write_policy = gc::WritePolicy::kWriteThrough;
  gc::GaussianCache cache(cfg, mem);
  const std::uint32_t v = 0x01020304;
  std::uint32_t got = 0;
  // lookup 1 + fill 4 + array write 1 + write-through of 4 bytes in one beat (1 + 1 + 1).
  EXPECT_EQ(cache.write(0, &v, 4, 0, 0), 9u);
  EXPECT_EQ(mem.word(0), v);
  EXPECT_FALSE(cache.isDirty(0));
  EXPECT_EQ(cache.read(32, &got, 4, 0, 9), 6u);  // the clean victim is dropped
  // Line 0 was evicted: allocate (evicting 32, clean) then write through 4 bytes at 6, which
  // straddle two 8-byte beats: 1 + 2 + 1.
  EXPECT_EQ(cache.write(6, &v, 4, 0, 15), 1u + 4u + 1u + 4u);
  EXPECT_EQ(cache.write(6, &v, 4, 0, 25), 1u + 4u);  // hit + write-through
  EXPECT_EQ(cache.flush(0, 30), 0u);
  using K = gc::BurstKind;
  const std::vector<Burst> want = {
      {K::kFill, 0, 16, 0, 1},  {K::kWriteThrough, 0, 4, 0, 6},  {K::kFill, 32, 16, 0, 10},
      {K::kFill, 0, 16, 0, 16}, {K::kWriteThrough, 6, 4, 0, 21}, {K::kWriteThrough, 6, 4, 0, 26},
  };
  EXPECT_EQ(mem.log, want);
  EXPECT_EQ(cache.counters(0).write_throughs, 3u);
  EXPECT_EQ(cache.counters(0).write_backs, 0u);
  EXPECT_EQ(cache.counters(0).evictions, 2u);
  EXPECT_EQ(cache.counters(0).write_hits, 1u);
}

TEST(WritePolicies, WriteAroundMissesGoStraightToMemory) {
  for (const gc::WritePolicy w : {gc::WritePolicy::kWriteBack, gc::WritePolicy::kWriteThrough}) {
    LoggingMemory mem(256);
    gc::CacheConfig cfg = smallCache(32, 16, 1);
    cfg.write_policy = w;
    cfg.write_allocate = false;
    gc::GaussianCache cache(cfg, mem);
    const std::uint32_t v = 7, v2 = 9;
    std::uint32_t got = 0;
    EXPECT_EQ(cache.write(0, &v, 4, 0, 0), 1u + 3u);  // lookup + 4-byte write burst
    EXPECT_FALSE(cache.contains(0));
    EXPECT_EQ(mem.word(0), v);
    EXPECT_EQ(cache.read(0, &got, 4, 0, 4), 6u);
    EXPECT_EQ(got, v);
    // Now resident: a hit. Write-back: dirty, memory stale; write-through: memory updated.
    EXPECT_EQ(cache.write(0, &v2, 4, 0, 10), w == gc::WritePolicy::kWriteBack ? 1u : 4u);
    EXPECT_EQ(mem.word(0), w == gc::WritePolicy::kWriteBack ? v : v2);
    EXPECT_EQ(cache.isDirty(0), w == gc::WritePolicy::kWriteBack);
    EXPECT_EQ(cache.counters(0).uncached_writes, 1u);
    EXPECT_EQ(cache.counters(0).write_misses, 1u);
    EXPECT_EQ(cache.counters(0).write_hits, 1u);
    EXPECT_EQ(mem.log.front(), (Burst{gc::BurstKind::kUncachedWrite, 0, 4, 0, 1}));
  }
}

TEST(NoCache, EveryAccessIsOneBurstAtItsOwnSize) {
  LoggingMemory mem(4096);
  gc::CacheConfig cfg = smallCache(0, 64, 11);
  cfg.uncached_access = gc::UncachedAccess::kBurst;
  gc::GaussianCache cache(cfg, mem);
  EXPECT_FALSE(cache.enabled());
  std::vector<std::uint8_t> node(228, 5), got(228, 0);
  // 228 bytes at 4: ceil((4 + 228) / 8) = 29 beats + address phase + latency; no lookup cost.
  EXPECT_EQ(cache.write(4, node.data(), 228, 2, 10), 31u);
  EXPECT_EQ(cache.read(4, got.data(), 228, 2, 41), 31u);
  EXPECT_EQ(got, node);
  EXPECT_EQ(cache.flush(2, 72), 0u);
  const std::vector<Burst> want = {{gc::BurstKind::kUncachedWrite, 4, 228, 2, 10},
                                   {gc::BurstKind::kUncachedRead, 4, 228, 2, 41}};
  EXPECT_EQ(mem.log, want);
  const gc::CacheCounters& c = cache.counters(2);
  EXPECT_EQ(c.read_misses, 1u);
  EXPECT_EQ(c.write_misses, 1u);
  EXPECT_EQ(c.hits(), 0u);
  EXPECT_EQ(c.uncached_reads, 1u);
  EXPECT_EQ(c.uncached_writes, 1u);
  EXPECT_EQ(c.fills, 0u);
  EXPECT_EQ(c.bytes_from_memory, 228u);
  EXPECT_EQ(c.hitRate(), 0.0);
  EXPECT_EQ(cache.residentLineCount(), 0u);
}

TEST(Splitting, AnAccessSpanningLinesIsOneAccessPerLine) {
  LoggingMemory mem(1024);
  gc::GaussianCache cache(smallCache(128, 16, 2), mem);
  std::vector<std::uint8_t> b(40, 1);
  // [10, 50) touches lines 0, 16, 32, 48: four misses, one lookup, each fill + array write + 1
  // cycle for the line's word, less the first word's cycle (in the data latency, 0 here).
  EXPECT_EQ(cache.write(10, b.data(), 40, 0, 0), 1u + 4u * (4u + 1u + 1u) - 1u);
  EXPECT_EQ(cache.counters(0).writes, 1u);
  EXPECT_EQ(cache.counters(0).write_misses, 4u);
  EXPECT_EQ(cache.counters(0).write_bytes, 40u);
  EXPECT_EQ(cache.read(12, b.data(), 20, 0, 20), 2u);  // two hits
  EXPECT_EQ(cache.counters(0).read_hits, 2u);
  const std::vector<std::uint32_t> lines = {0, 16, 32, 48};
  EXPECT_EQ(cache.residentLines(), lines);
  ASSERT_EQ(mem.log.size(), 4u);
  EXPECT_EQ(mem.log[3].issue, 1u + 3u * 6u);  // the 4th fill follows three line accesses
}

// peek/poke see the same bytes as read/write and leave everything else as it was: a twin cache
// that never sees them makes the same decisions afterwards.
TEST(DebugAccess, PeekAndPokeNeverChangeStateOrCounters) {
  for (const gc::WritePolicy w : {gc::WritePolicy::kWriteBack, gc::WritePolicy::kWriteThrough}) {
    gc::CacheConfig cfg = smallCache(64, 16, 2);
    cfg.write_policy = w;
    cfg.replacement = gc::Replacement::kLru;
    gc::HostBackingMemory mem_a(1024), mem_b(1024);
    gc::GaussianCache a(cfg, mem_a), b(cfg, mem_b);
    gc::testing::EventRecorder rec_a, rec_b;
    a.setListener(&rec_a);
    b.setListener(&rec_b);
    const std::uint8_t data[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    std::uint8_t buf[8];
    for (gc::GaussianCache* c : {&a, &b}) {
      c->write(0, data, 8);  // line 0 (set 0), dirty under write-back
      c->read(16, buf, 4);   // line 16 (set 1), clean
      c->read(64, buf, 4);   // line 64 (set 0)
    }
    const gc::CacheCounters before = a.counters(0);
    const std::uint8_t p[6] = {9, 9, 9, 9, 9, 9};
    a.poke(14, p, 6);  // into line 0 (resident) and line 16 (resident, clean)
    b.poke(14, p, 6);
    std::uint8_t seen[12];
    a.peek(10, seen, 12);  // line 0 from the cache, line 16 from the cache
    const std::uint8_t want_seen[12] = {0, 0, 0, 0, 9, 9, 9, 9, 9, 9, 0, 0};
    EXPECT_TRUE(std::equal(seen, seen + 12, want_seen));
    a.peek(200, seen, 12);  // not resident: from memory
    EXPECT_EQ(a.counters(0), before);
    EXPECT_FALSE(a.isDirty(16));  // poke keeps a clean line clean...
    std::uint8_t m[2];
    mem_a.peek(16, m, 2);
    EXPECT_EQ(m[0], 9);  // ...by writing the memory too
    EXPECT_EQ(a.isDirty(0), w == gc::WritePolicy::kWriteBack);
    // The same three further misses give the same victims in both.
    for (gc::GaussianCache* c : {&a, &b}) {
      c->read(128, buf, 1);
      c->read(32, buf, 1);
      c->read(192, buf, 1);
    }
    EXPECT_EQ(rec_a.events, rec_b.events);
    a.flush();
    b.flush();
    std::vector<std::uint8_t> ma(1024), mb(1024);
    mem_a.peek(0, ma.data(), 1024);
    mem_b.peek(0, mb.data(), 1024);
    EXPECT_EQ(ma, mb);
    EXPECT_EQ(ma[14], 9);
    EXPECT_EQ(ma[0], 1);
  }
}

TEST(Requesters, VictimWriteBacksAreChargedToTheRequesterWhoseMissEvictedThem) {
  gc::HostBackingMemory mem(1024);
  gc::GaussianCache cache(smallCache(32, 16, 1), mem);
  const std::uint32_t v = 1;
  cache.write(0, &v, 4, gc::requester::kFusionEngine);
  std::uint32_t got;
  cache.read(32, &got, 4, gc::requester::kRegressionUnit);
  EXPECT_EQ(cache.counters(gc::requester::kFusionEngine).write_backs, 0u);
  EXPECT_EQ(cache.counters(gc::requester::kFusionEngine).write_misses, 1u);
  EXPECT_EQ(cache.counters(gc::requester::kRegressionUnit).write_backs, 1u);
  EXPECT_EQ(cache.counters(gc::requester::kRegressionUnit).evictions, 1u);
  EXPECT_EQ(cache.counters(gc::requester::kRTreeEngine), gc::CacheCounters{});
  EXPECT_EQ(cache.counters(200), gc::CacheCounters{});  // never used
  EXPECT_EQ(cache.requesterCount(), 3u);
  EXPECT_EQ(cache.total().fills, 2u);
  cache.resetCounters();
  EXPECT_EQ(cache.total(), gc::CacheCounters{});
  EXPECT_TRUE(cache.contains(32));  // counters only
}

TEST(Errors, AccessesBeyondTheMemoryAndBadRequesterIdsThrow) {
  gc::HostBackingMemory mem(1024, plainBus());
  gc::GaussianCache cache(smallCache(64, 16, 2), mem);
  std::uint8_t b[8];
  EXPECT_THROW(cache.read(1020, b, 8), std::out_of_range);
  EXPECT_THROW(cache.write(1024, b, 1), std::out_of_range);
  EXPECT_THROW(cache.peek(0xfffffffcu, b, 8), std::out_of_range);
  EXPECT_THROW(cache.read(0, b, 1, gc::kMaxRequesters), std::out_of_range);
  EXPECT_EQ(cache.read(1020, b, 4), 6u);  // the last bytes are fine
  EXPECT_EQ(cache.read(5000, b, 0), 0u);  // empty accesses are no-ops
  try {
    cache.read(1020, b, 8, 0);
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(e.what(),
                 "cache read of 8 B at offset 1020 is beyond the backing memory's 1024 B");
  }
}

TEST(Errors, AFailingFillLeavesTheCacheConsistent) {
  LoggingMemory mem(1024);
  gc::GaussianCache cache(smallCache(32, 16, 1), mem);
  const std::uint32_t v = 0x55;
  cache.write(0, &v, 4);
  mem.fail_reads = true;
  std::uint32_t got = 0;
  EXPECT_THROW(cache.read(32, &got, 4), std::runtime_error);  // victim 0 written back first
  EXPECT_FALSE(cache.contains(0));
  EXPECT_FALSE(cache.contains(32));
  EXPECT_EQ(mem.word(0), v);
  mem.fail_reads = false;
  EXPECT_EQ(cache.read(0, &got, 4), 6u);
  EXPECT_EQ(got, v);
}

TEST(Flush, InvalidateDropsEverythingAndFlushFirstKeepsTheData) {
  gc::HostBackingMemory mem(1024);
  gc::GaussianCache cache(smallCache(64, 16, 2), mem);
  const std::uint32_t v = 42;
  cache.write(100, &v, 4);
  cache.flush();
  cache.invalidate();
  EXPECT_EQ(cache.residentLineCount(), 0u);
  std::uint32_t got = 0;
  cache.read(100, &got, 4);
  EXPECT_EQ(got, v);
  EXPECT_EQ(cache.counters(0).read_misses, 1u);
  cache.write(100, &got, 4);
  EXPECT_EQ(cache.dirtyLineCount(), 1u);
}

}  // namespace
