// The structural timing of the cache's data and tag arrays and of a disabled cache's single-beat
// accesses (docs/cache.md "Timing"), worked by hand from the formula:
//   access = tag + data - 1 + sum over the lines touched of ceil(words / banks)
//   miss   += (dirty victim: line words / banks + write-back) + fill + line words / banks
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "gleanmer/cache/backing_memory.h"
#include "gleanmer/cache/gaussian_cache.h"

namespace gc = gleanmer::cache;

namespace {

// The chip's cache (44 KB, 11 ways, 64-byte lines) with the given data array.
gc::CacheConfig chipCache(std::uint32_t width, std::uint32_t banks = 1) {
  gc::CacheConfig c;
  c.data_width_bytes = width;
  c.banks = banks;
  return c;
}

// Cycles of a hit on a `n`-byte read at `off` (the line(s) filled first).
gc::Cycles hitCycles(const gc::CacheConfig& c, std::uint32_t off, std::uint32_t n) {
  gc::HostBackingMemory mem(64 * 1024);
  gc::GaussianCache cache(c, mem);
  std::vector<std::uint8_t> b(n);
  cache.read(off, b.data(), n);
  EXPECT_EQ(cache.counters(0).read_misses, (off % 64 + n + 63) / 64);
  const gc::Cycles t = cache.read(off, b.data(), n);
  EXPECT_EQ(cache.counters(0).read_hits, (off % 64 + n + 63) / 64);
  return t;
}

// A 200-byte R-tree node at a line boundary: 64 + 64 + 64 + 8 bytes, 8 + 8 + 8 + 1 words of
// 8 bytes, so tag 1 + data 1 - 1 + 25 = 26 cycles; 4-byte words double the words (50): 51.
TEST(CacheTiming, HalvingTheDataWidthDoublesANodeReadsWordCycles) {
  EXPECT_EQ(hitCycles(chipCache(8), 1024, 200), 1u + 1u - 1u + 25u);
  EXPECT_EQ(hitCycles(chipCache(4), 1024, 200), 1u + 1u - 1u + 50u);
  EXPECT_EQ(hitCycles(chipCache(4), 1024, 200) - hitCycles(chipCache(8), 1024, 200), 25u);
  // 16-byte words: 4 + 4 + 4 + 1 words.
  EXPECT_EQ(hitCycles(chipCache(16), 1024, 200), 1u + 13u);
  // Unaligned: [1028, 1228) touches words 128..153 of 8 bytes, lines cut at 1088, 1152, 1216:
  // 8 + 8 + 8 + 2 words.
  EXPECT_EQ(hitCycles(chipCache(8), 1028, 200), 1u + 26u);
}

// Banks move that many words per cycle: 25 words of one node in 2 banks take 4 + 4 + 4 + 1
// cycles (per line, rounded up), in 4 banks 2 + 2 + 2 + 1.
TEST(CacheTiming, BanksReadThatManyWordsPerCycle) {
  EXPECT_EQ(hitCycles(chipCache(8, 2), 1024, 200), 1u + 13u);
  EXPECT_EQ(hitCycles(chipCache(8, 4), 1024, 200), 1u + 7u);
  // A single word costs tag + data whatever the banks.
  EXPECT_EQ(hitCycles(chipCache(8, 4), 1024, 4), 2u);
  gc::CacheConfig slow = chipCache(8);
  slow.tag_latency_cycles = 2;
  slow.data_latency_cycles = 3;
  EXPECT_EQ(hitCycles(slow, 1024, 4), 5u);
  EXPECT_EQ(hitCycles(slow, 1024, 64), 2u + 3u + 7u);
}

// A miss writes the line into the array (64 / 8 = 8 cycles) after the fill burst, and a dirty
// victim is read out of it (8 cycles) before its write-back.
TEST(CacheTiming, FillsAndWriteBacksMoveTheLineThroughTheArray) {
  gc::HostBackingMemory mem(64 * 1024);
  gc::CacheConfig c = chipCache(8);
  c.capacity_bytes = 64 * 11;  // one set: line 11 * 64 evicts line 0
  gc::GaussianCache cache(c, mem);
  const gc::Cycles fill = mem.burstCycles(0, 64, false);
  const gc::Cycles write_back = mem.burstCycles(0, 64, true);
  std::uint32_t v = 1;
  EXPECT_EQ(cache.write(0, &v, 4), 1u + fill + 8u + 1u);
  for (std::uint32_t line = 1; line < 11; ++line)
    cache.read(line * 64, &v, 4);
  EXPECT_EQ(cache.read(11 * 64, &v, 4), 1u + (8u + write_back) + (fill + 8u) + 1u);
  EXPECT_EQ(cache.counters(0).write_backs, 1u);
  // 4 banks: a line moves in 2 cycles.
  gc::CacheConfig b = chipCache(8, 4);
  gc::GaussianCache banked(b, mem);
  EXPECT_EQ(banked.read(4096, &v, 4), 1u + fill + 2u + 1u);
}

// Without a cache, `single` issues one single-beat transaction per bus word, one after the
// other: an 88-byte record on an 8-byte bus is 11 transactions, each arbitration + address
// phase + 1 beat + response + latency (1 each by default: 5 cycles); `burst` is one burst.
TEST(CacheTiming, SingleBeatUncachedAccessesCostOneTransactionPerBusWord) {
  gc::HostBackingMemory mem(64 * 1024);
  const gc::HostMemoryTiming& t = mem.timing();
  const gc::Cycles each = t.arbitration_cycles + t.address_phase_cycles + 1u + t.response_cycles +
                          t.read_latency_cycles;
  EXPECT_EQ(each, 5u);
  gc::CacheConfig none;
  none.capacity_bytes = 0;
  ASSERT_EQ(none.uncached_access, gc::UncachedAccess::kSingle);  // the default
  gc::GaussianCache single(none, mem);
  std::vector<std::uint8_t> rec(88);
  EXPECT_EQ(single.read(256, rec.data(), 88), 11u * each);
  EXPECT_EQ(single.counters(0).uncached_reads, 11u);
  EXPECT_EQ(single.counters(0).read_misses, 1u);  // one access
  // Unaligned: [260, 348) touches 12 bus words.
  EXPECT_EQ(single.read(260, rec.data(), 88), 12u * each);
  none.uncached_access = gc::UncachedAccess::kBurst;
  gc::GaussianCache burst(none, mem);
  EXPECT_EQ(burst.read(256, rec.data(), 88), t.arbitration_cycles + t.address_phase_cycles + 11u +
                                                 t.response_cycles + t.read_latency_cycles);
  EXPECT_EQ(burst.counters(0).uncached_reads, 1u);
  // The bytes are the same either way.
  std::vector<std::uint8_t> data(88);
  for (std::size_t i = 0; i < data.size(); ++i)
    data[i] = static_cast<std::uint8_t>(i * 7);
  single.write(512, data.data(), 88);
  EXPECT_EQ(single.counters(0).uncached_writes, 11u);
  burst.read(512, rec.data(), 88);
  EXPECT_EQ(rec, data);
}

}  // namespace
