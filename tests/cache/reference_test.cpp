// GaussianCache against the independent reference model (reference_cache.h) on random and
// adversarial traces: after every operation the returned cycles, the bytes read, the line events
// (fills, evictions with their victims, flushes), the counters of every requester and, every few
// operations, the resident lines must be identical; the bytes read must also equal the last bytes
// written (a shadow copy), and after a final flush the backing memory must hold exactly them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "gleanmer/cache/gaussian_cache.h"
#include "reference_cache.h"

namespace gc = gleanmer::cache;
using gc::testing::ReferenceCache;

namespace {

struct Geometry {
  const char* name;
  gc::CacheConfig config;
  std::uint32_t memory_bytes;
};

gc::CacheConfig make(std::uint32_t capacity, std::uint32_t line, std::uint32_t ways,
                     gc::Replacement r, gc::WritePolicy w, bool allocate,
                     std::uint32_t tag_latency = 1, std::uint32_t data_width = 8,
                     std::uint32_t banks = 1, std::uint32_t data_latency = 1) {
  gc::CacheConfig c;
  c.capacity_bytes = capacity;
  c.line_bytes = line;
  c.ways = ways;
  c.replacement = r;
  c.write_policy = w;
  c.write_allocate = allocate;
  c.tag_latency_cycles = tag_latency;
  c.data_width_bytes = std::min(data_width, line);
  c.banks = banks;
  c.data_latency_cycles = data_latency;
  return c;
}

constexpr auto kLru = gc::Replacement::kLru;
constexpr auto kPlru = gc::Replacement::kTreePlru;
constexpr auto kWb = gc::WritePolicy::kWriteBack;
constexpr auto kWt = gc::WritePolicy::kWriteThrough;

const std::vector<Geometry>& geometries() {
  static const std::vector<Geometry> g = {
      {"default_44k_11way_lru_wb", make(44 * 1024, 64, 11, kLru, kWb, true), 512 * 1024},
      {"44k_11way_plru_wb", make(44 * 1024, 64, 11, kPlru, kWb, true), 512 * 1024},
      {"44k_4way_176sets_plru_wt", make(44 * 1024, 64, 4, kPlru, kWt, true), 256 * 1024},
      {"44k_4way_176sets_lru_wb_noalloc", make(44 * 1024, 64, 4, kLru, kWb, false), 256 * 1024},
      {"1k_direct_lru_wb_noalloc", make(1024, 16, 1, kLru, kWb, false, 2), 16 * 1024},
      {"44k_11way_4B_words_2_banks_lru_wb", make(44 * 1024, 64, 11, kLru, kWb, true, 1, 4, 2, 2),
       512 * 1024},
      {"1536_3way_32B_words_data_latency_0_plru_wt",
       make(1536, 32, 3, kPlru, kWt, true, 2, 32, 1, 0), 16 * 1024},
      {"1536_3way_16sets_plru_wb", make(1536, 32, 3, kPlru, kWb, true), 16 * 1024},
      {"960_5way_6sets_plru_wt_noalloc", make(960, 32, 5, kPlru, kWt, false), 8 * 1024},
      {"672_6way_7sets_plru_wt", make(672, 16, 6, kPlru, kWt, true, 0, 4, 4, 0), 8 * 1024},
      {"224_7way_8sets_4B_lines_plru_wb", make(224, 4, 7, kPlru, kWb, true), 2 * 1024},
      {"512_full_16way_lru_wb", make(512, 32, gc::kFullyAssociative, kLru, kWb, true), 4 * 1024},
      {"704_full_11way_plru_wb", make(704, 64, gc::kFullyAssociative, kPlru, kWb, true), 8 * 1024},
      {"16k_4k_lines_2way_lru_wb", make(16 * 1024, 4096, 2, kLru, kWb, true), 64 * 1024},
      {"no_cache_single", make(0, 64, 11, kLru, kWb, true), 64 * 1024},
      {"no_cache_burst",
       [] {
         gc::CacheConfig c = make(0, 64, 11, kLru, kWb, true);
         c.uncached_access = gc::UncachedAccess::kBurst;
         return c;
       }(),
       64 * 1024},
  };
  return g;
}

enum class Op { kRead, kWrite, kPeek, kPoke, kFlush };
struct Access {
  Op op;
  std::uint32_t off;
  std::uint32_t n;
  gc::RequesterId who;
};
using Trace = std::vector<Access>;

std::uint32_t lineBytes(const Geometry& g) {
  return g.config.line_bytes;
}
std::uint32_t setsOf(const Geometry& g) {
  if (g.config.capacity_bytes == 0) return 1;
  const std::uint32_t lines = g.config.capacity_bytes / g.config.line_bytes;
  return g.config.ways == gc::kFullyAssociative ? 1 : lines / g.config.ways;
}
std::uint32_t waysOf(const Geometry& g) {
  if (g.config.capacity_bytes == 0) return 1;
  const std::uint32_t lines = g.config.capacity_bytes / g.config.line_bytes;
  return g.config.ways == gc::kFullyAssociative ? lines : g.config.ways;
}

Access clampTo(const Geometry& g, Access a) {
  if (a.n == 0) a.n = 1;
  if (a.off >= g.memory_bytes) a.off %= g.memory_bytes;
  if (a.off + a.n > g.memory_bytes) a.n = g.memory_bytes - a.off;
  return a;
}

// Mixed locality: a drifting hot window (like an R-tree walk near one subregion), uniform
// accesses, same-set conflicts; all operations, four requesters.
Trace randomTrace(const Geometry& g, std::uint32_t seed, int count) {
  std::mt19937 rng(seed);
  auto uni = [&](std::uint32_t n) { return n == 0 ? 0u : static_cast<std::uint32_t>(rng() % n); };
  const std::uint32_t line = lineBytes(g);
  const std::uint32_t stride = setsOf(g) * line;
  std::uint32_t hot = uni(g.memory_bytes);
  const std::uint32_t window = std::max<std::uint32_t>(g.config.capacity_bytes / 2, 4 * line);
  Trace t;
  for (int i = 0; i < count; ++i) {
    Access a{};
    const std::uint32_t k = uni(100);
    a.op = k < 52   ? Op::kRead
           : k < 88 ? Op::kWrite
           : k < 93 ? Op::kPeek
           : k < 98 ? Op::kPoke
                    : Op::kFlush;
    a.who = uni(4);
    const std::uint32_t where = uni(10);
    if (where < 6) {
      a.off = hot + uni(window);
    } else if (where < 8) {
      a.off = uni(g.memory_bytes);
    } else {
      a.off = (hot / stride) * stride + uni(waysOf(g) + 2) * stride + uni(line);
    }
    a.n = 1 + uni(uni(4) == 0 ? 3 * line + 5 : 48);
    if (uni(200) == 0) hot = uni(g.memory_bytes);
    if (uni(4) == 0) hot += line;
    t.push_back(clampTo(g, a));
  }
  return t;
}

// ways + 1 lines of one set in a loop: LRU misses every time; PLRU does what its bits say.
Trace thrashTrace(const Geometry& g) {
  const std::uint32_t stride = setsOf(g) * lineBytes(g);
  Trace t;
  for (int rep = 0; rep < 40; ++rep) {
    for (std::uint32_t k = 0; k <= waysOf(g); ++k) {
      t.push_back(clampTo(g, {rep % 3 == 0 ? Op::kWrite : Op::kRead, k * stride + 4u * (k % 2), 4,
                              static_cast<gc::RequesterId>(k % 2)}));
    }
  }
  return t;
}

// Sequential sweeps over twice the capacity with accesses that straddle lines, and accesses that
// end at the last byte of the memory.
Trace sweepTrace(const Geometry& g) {
  const std::uint32_t line = lineBytes(g);
  const std::uint32_t span =
      std::min(g.memory_bytes, std::max<std::uint32_t>(2 * g.config.capacity_bytes, 8 * line));
  Trace t;
  for (int rep = 0; rep < 3; ++rep) {
    for (std::uint32_t off = line - 1; off + 2 * line + 3 <= span; off += line + 7) {
      t.push_back(clampTo(g, {rep == 1 ? Op::kWrite : Op::kRead, off, 2 * line + 3, 1}));
    }
    t.push_back({Op::kWrite, g.memory_bytes - 3, 3, 2});
    t.push_back({Op::kRead, g.memory_bytes - line - 1, line + 1, 2});
    t.push_back(clampTo(g, {Op::kPoke, g.memory_bytes - 2 * line - 3, line + 5, 0}));
    t.push_back({Op::kPeek, g.memory_bytes - 2 * line - 1, 2 * line + 1, 0});
  }
  t.push_back({Op::kFlush, 0, 0, 3});
  return t;
}

void runTrace(const Geometry& g, const Trace& trace) {
  SCOPED_TRACE(g.name);
  gc::HostBackingMemory mem(g.memory_bytes);
  gc::GaussianCache cache(g.config, mem);
  gc::testing::EventRecorder rec;
  cache.setListener(&rec);
  ReferenceCache ref(g.config, g.memory_bytes, [&](std::uint32_t off, std::uint32_t n, bool write) {
    return mem.burstCycles(off, n, write);
  });
  std::vector<std::uint8_t> shadow(g.memory_bytes, 0);  // the last bytes written
  std::mt19937 rng(7);
  std::vector<std::uint8_t> buf, buf_ref;
  gc::Cycles now = 0;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const Access& a = trace[i];
    SCOPED_TRACE("operation " + std::to_string(i) + " off " + std::to_string(a.off) + " n " +
                 std::to_string(a.n));
    buf.assign(a.n, 0);
    buf_ref.assign(a.n, 0);
    switch (a.op) {
      case Op::kRead: {
        const gc::Cycles c = cache.read(a.off, buf.data(), a.n, a.who, now);
        const gc::Cycles c_ref = ref.read(a.off, buf_ref.data(), a.n, a.who);
        ASSERT_EQ(c, c_ref);
        now += c;
        ASSERT_EQ(buf, buf_ref);
        ASSERT_TRUE(std::equal(buf.begin(), buf.end(), shadow.begin() + a.off));
        break;
      }
      case Op::kWrite:
      case Op::kPoke: {
        for (auto& b : buf)
          b = static_cast<std::uint8_t>(rng());
        std::copy(buf.begin(), buf.end(), shadow.begin() + a.off);
        if (a.op == Op::kWrite) {
          const gc::Cycles c = cache.write(a.off, buf.data(), a.n, a.who, now);
          ASSERT_EQ(c, ref.write(a.off, buf.data(), a.n, a.who));
          now += c;
        } else {
          cache.poke(a.off, buf.data(), a.n);
          ref.poke(a.off, buf.data(), a.n);
        }
        break;
      }
      case Op::kPeek:
        cache.peek(a.off, buf.data(), a.n);
        ASSERT_TRUE(std::equal(buf.begin(), buf.end(), shadow.begin() + a.off));
        for (std::uint32_t k = 0; k < a.n; ++k)
          ASSERT_EQ(buf[k], ref.byteAt(a.off + k));
        break;
      case Op::kFlush:
        ASSERT_EQ(cache.flush(a.who, now), ref.flush(a.who));
        ASSERT_EQ(cache.dirtyLineCount(), 0u);
        break;
    }
    ASSERT_EQ(rec.events, ref.events());
    rec.events.clear();
    ref.events().clear();
    for (gc::RequesterId who = 0; who < 4; ++who)
      ASSERT_EQ(cache.counters(who), ref.counters(who)) << "requester " << who;
    if (i % 32 == 0 || i + 1 == trace.size()) {
      ASSERT_EQ(cache.residentLines(), ref.residentLines());
      ASSERT_EQ(cache.dirtyLineCount(), ref.dirtyLines());
    }
  }
  ASSERT_LE(cache.residentLineCount(), g.config.capacity_bytes / g.config.line_bytes);
  cache.flush(0, now);
  ref.flush(0);
  std::vector<std::uint8_t> all(g.memory_bytes);
  mem.peek(0, all.data(), g.memory_bytes);
  EXPECT_TRUE(all == shadow) << "backing memory after flush differs from the bytes written";
  EXPECT_TRUE(all == ref.memory());
  // The memory saw exactly the bursts the counters report.
  const gc::CacheCounters tot = cache.total();
  EXPECT_EQ(mem.stats().read_bursts, tot.fills + tot.uncached_reads);
  EXPECT_EQ(mem.stats().write_bursts, tot.write_backs + tot.write_throughs + tot.uncached_writes);
  EXPECT_EQ(mem.stats().read_bytes, tot.bytes_from_memory);
  EXPECT_EQ(mem.stats().write_bytes, tot.bytes_to_memory);
  EXPECT_EQ(mem.stats().read_cycles + mem.stats().write_cycles, tot.memory_cycles);
}

class ReferenceTrace : public ::testing::TestWithParam<std::size_t> {
 protected:
  const Geometry& geometry() const { return geometries()[GetParam()]; }
};

TEST_P(ReferenceTrace, RandomTraceMatchesTheReference) {
  for (std::uint32_t seed : {1u, 2u, 3u})
    runTrace(geometry(), randomTrace(geometry(), seed, 6000));
}

TEST_P(ReferenceTrace, ThrashingOneSetMatchesTheReference) {
  runTrace(geometry(), thrashTrace(geometry()));
}

TEST_P(ReferenceTrace, LineStraddlingSweepsMatchTheReference) {
  runTrace(geometry(), sweepTrace(geometry()));
}

INSTANTIATE_TEST_SUITE_P(Geometries, ReferenceTrace,
                         ::testing::Range<std::size_t>(0, geometries().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& p) {
                           return std::string(geometries()[p.param].name);
                         });

// LRU on a cyclic loop of ways + 1 lines of one set misses on every access after the first pass
// (the reference agrees on everything, but this would also catch a shared bug in both).
TEST(ReferenceTraceFacts, LruMissesEveryTimeOnACyclicLoopLongerThanTheSet) {
  const gc::CacheConfig cfg = make(44 * 1024, 64, 11, kLru, kWb, true);
  gc::HostBackingMemory mem(512 * 1024);
  gc::GaussianCache cache(cfg, mem);
  const std::uint32_t stride = 64 * 64;  // 64 sets x 64 B
  std::uint8_t b[4];
  for (int rep = 0; rep < 10; ++rep) {
    for (std::uint32_t k = 0; k < 12; ++k)
      cache.read(k * stride, b, 4);
  }
  EXPECT_EQ(cache.counters(0).read_hits, 0u);
  EXPECT_EQ(cache.counters(0).read_misses, 120u);
  EXPECT_EQ(cache.counters(0).evictions, 120u - 11u);
}

}  // namespace
