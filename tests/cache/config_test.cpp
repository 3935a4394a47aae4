// Cache configurations: geometry of valid ones (non-power-of-two sets and ways, fully associative,
// no cache), one-line errors for bad ones, names; HostBackingMemory's latency model.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "gleanmer/cache/backing_memory.h"
#include "gleanmer/cache/gaussian_cache.h"

namespace gc = gleanmer::cache;

namespace {

gc::CacheConfig cfg(std::uint32_t capacity, std::uint32_t line, std::uint32_t ways) {
  gc::CacheConfig c;
  c.capacity_bytes = capacity;
  c.line_bytes = line;
  c.ways = ways;
  return c;
}

std::string errorOf(const gc::CacheConfig& c) {
  try {
    gc::validateCacheConfig(c);
  } catch (const gc::CacheConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CacheConfig, TheDefaultIsTheChips44KbCacheAs11WaysOf4Kb) {
  const gc::CacheConfig c;
  const gc::CacheGeometry g = gc::cacheGeometry(c);
  EXPECT_EQ(c.capacity_bytes, 45056u);
  EXPECT_EQ(g.lines, 704u);
  EXPECT_EQ(g.ways, 11u);
  EXPECT_EQ(g.sets, 64u);
  EXPECT_EQ(g.line_shift, 6u);
  EXPECT_EQ(g.word_shift, 3u);  // 64-bit data-array words
  EXPECT_EQ(g.bank_shift, 0u);  // one word per cycle
  EXPECT_EQ(gc::describe(c),
            "44 KB, 64 B lines, 11-way, 64 sets, lru, write_back, write allocate, 8 B x 1 bank "
            "data words, tag 1 + data 1 cycles");
}

TEST(CacheConfig, NonPowerOfTwoSetsFullAssociativityAndNoCache) {
  EXPECT_EQ(gc::cacheGeometry(cfg(44 * 1024, 64, 4)).sets, 176u);
  EXPECT_EQ(gc::cacheGeometry(cfg(44 * 1024, 32, 1)).sets, 1408u);
  const gc::CacheGeometry full = gc::cacheGeometry(cfg(44 * 1024, 64, gc::kFullyAssociative));
  EXPECT_EQ(full.sets, 1u);
  EXPECT_EQ(full.ways, 704u);
  EXPECT_EQ(gc::describe(cfg(1024, 64, gc::kFullyAssociative)),
            "1 KB, 64 B lines, fully associative (16 ways), lru, write_back, write allocate, 8 B x "
            "1 bank data words, tag 1 + data 1 cycles");
  const gc::CacheGeometry none = gc::cacheGeometry(cfg(0, 64, 11));
  EXPECT_EQ(none.lines, 0u);
  EXPECT_EQ(gc::describe(cfg(0, 64, 11)), "no cache, single");
  gc::CacheConfig odd = cfg(960, 32, 5);
  odd.replacement = gc::Replacement::kTreePlru;
  odd.write_policy = gc::WritePolicy::kWriteThrough;
  odd.write_allocate = false;
  odd.tag_latency_cycles = 2;
  odd.data_width_bytes = 16;
  odd.banks = 2;
  EXPECT_EQ(gc::describe(odd),
            "960 B, 32 B lines, 5-way, 6 sets, plru, write_through, no write allocate, 16 B x 2 "
            "banks data words, tag 2 + data 1 cycles");
}

TEST(CacheConfig, BadConfigurationsGiveOneLineErrors) {
  EXPECT_EQ(errorOf(cfg(44 * 1024, 48, 11)), "cache.line_bytes = 48 is not a power of two");
  EXPECT_EQ(errorOf(cfg(44 * 1024, 0, 11)), "cache.line_bytes = 0 is not a power of two");
  EXPECT_EQ(errorOf(cfg(1024, 2, 1)), "cache.line_bytes = 2 is outside [4, 4096]");
  EXPECT_EQ(errorOf(cfg(16384, 8192, 1)), "cache.line_bytes = 8192 is outside [4, 4096]");
  EXPECT_EQ(errorOf(cfg(44 * 1024, 64, 0)),
            "cache.ways = 0: the associativity must be at least 1 (or fully associative)");
  EXPECT_EQ(
      errorOf(cfg(45000, 64, 11)),
      "cache.capacity_bytes = 45000 is not a multiple of line size x ways (64 B x 11 = 704 B)");
  // 8 KB at the default 11 ways: one 4 KB bank per way, as the paper's 44 KB.
  EXPECT_EQ(errorOf(cfg(8 * 1024, 64, 11)),
            "cache.capacity_bytes = 8192 is not a multiple of line size x ways (64 B x 11 = "
            "704 B); set the ways with the size: 2 ways of 4096 B fit");
  EXPECT_EQ(
      errorOf(cfg(44 * 1024, 64, 7)),
      "cache.capacity_bytes = 45056 is not a multiple of line size x ways (64 B x 7 = 448 B); "
      "set the ways with the size: 11 ways of 4096 B fit");
  // Not a whole number of 4 KB banks: the divisor of the 30 lines nearest the 11 ways asked.
  EXPECT_EQ(errorOf(cfg(1920, 64, 11)),
            "cache.capacity_bytes = 1920 is not a multiple of line size x ways (64 B x 11 = "
            "704 B); set the ways with the size: 10 ways of 192 B fit");
  EXPECT_EQ(errorOf(cfg(1000, 64, gc::kFullyAssociative)),
            "cache.capacity_bytes = 1000 is not a multiple of the 64-byte line size");
  EXPECT_EQ(errorOf(cfg(0, 48, 1)), "cache.line_bytes = 48 is not a power of two");
  // The data array: power-of-two words no wider than a line, power-of-two banks that fit in it.
  gc::CacheConfig w = cfg(44 * 1024, 64, 11);
  w.data_width_bytes = 12;
  EXPECT_EQ(errorOf(w),
            "cache.data_width_bytes = 12 is not a power of two of at most the 64-byte line");
  w.data_width_bytes = 128;
  EXPECT_EQ(errorOf(w),
            "cache.data_width_bytes = 128 is not a power of two of at most the 64-byte line");
  w.data_width_bytes = 0;
  EXPECT_NE(errorOf(w).find("cache.data_width_bytes = 0"), std::string::npos);
  w.data_width_bytes = 16;
  w.banks = 3;
  EXPECT_EQ(errorOf(w), "cache.banks = 3 is not a power of two in [1, 64]");
  w.banks = 8;
  EXPECT_EQ(errorOf(w),
            "cache.banks x cache.data_width_bytes = 8 x 16 B is wider than the 64-byte line");
  w.banks = 4;
  EXPECT_EQ(errorOf(w), "");
  for (const std::string& e : {errorOf(cfg(45000, 64, 11)), errorOf(cfg(1, 3, 0))})
    EXPECT_EQ(e.find('\n'), std::string::npos);
  EXPECT_EQ(gc::checkCacheConfig(gc::CacheConfig{}), "");
  // The cache refuses them too, and a memory it cannot tile with lines.
  gc::HostBackingMemory mem(1000);
  EXPECT_THROW(gc::GaussianCache(cfg(1024, 48, 1), mem), gc::CacheConfigError);
  try {
    gc::GaussianCache c(cfg(1024, 64, 1), mem);
    FAIL();
  } catch (const gc::CacheConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "backing memory capacity 1000 B is not a multiple of the 64-byte cache line");
  }
  EXPECT_NO_THROW(gc::GaussianCache(cfg(0, 64, 1), mem));  // no cache: no lines to tile
}

TEST(CacheConfig, PolicyNames) {
  EXPECT_EQ(gc::parseReplacement("lru"), gc::Replacement::kLru);
  EXPECT_EQ(gc::parseReplacement("plru"), gc::Replacement::kTreePlru);
  EXPECT_EQ(gc::parseWritePolicy("write_back"), gc::WritePolicy::kWriteBack);
  EXPECT_EQ(gc::parseWritePolicy("write_through"), gc::WritePolicy::kWriteThrough);
  EXPECT_STREQ(gc::replacementName(gc::Replacement::kTreePlru), "plru");
  EXPECT_STREQ(gc::writePolicyName(gc::WritePolicy::kWriteThrough), "write_through");
  try {
    gc::parseReplacement("fifo");
    FAIL();
  } catch (const gc::CacheConfigError& e) {
    EXPECT_STREQ(e.what(), "cache.replacement = \"fifo\": expected \"lru\" or \"plru\"");
  }
  EXPECT_THROW(gc::parseWritePolicy("writeback"), gc::CacheConfigError);
}

// cycles = arbitration + sum over AXI bursts (4 KB pages, <= 256 beats) of (address phase +
// beats + response) + latency (+ the memory's words beyond one per beat). Defaults: 1 each.
TEST(HostBackingMemory, LatencyIsArbitrationAddressBeatsResponseAndLatency) {
  gc::HostBackingMemory m(1u << 20);
  EXPECT_EQ(m.burstCycles(0, 64, false), 1u + (1u + 8u + 1u) + 1u);
  EXPECT_EQ(m.burstCycles(4, 8, false), 1u + (1u + 2u + 1u) + 1u);         // unaligned: two beats
  EXPECT_EQ(m.burstCycles(4092, 8, true), 1u + 2u * (1u + 1u) + 2u + 1u);  // two 4 KB pages
  EXPECT_EQ(m.burstCycles(0, 2048, false), 1u + (1u + 256u + 1u) + 1u);
  EXPECT_EQ(m.burstCycles(0, 4096, false), 1u + 2u * (1u + 1u) + 512u + 1u);  // two bursts
  EXPECT_EQ(m.burstCycles(0, 0, false), 0u);
  gc::HostMemoryTiming t;
  t.bus_width_bytes = 16;
  t.address_phase_cycles = 3;
  t.arbitration_cycles = 2;
  t.response_cycles = 0;
  t.read_latency_cycles = 5;
  t.write_latency_cycles = 2;
  t.memory_word_bytes = 16;
  gc::HostBackingMemory w(4096, t);
  EXPECT_EQ(w.burstCycles(0, 64, false), 2u + 3u + 4u + 5u);
  EXPECT_EQ(w.burstCycles(8, 64, true), 2u + 3u + 5u + 2u);
}

// A memory word narrower than the bus beat: each 16-byte beat needs two 8-byte words, so the
// stall is one cycle per beat (the words beyond the beats).
TEST(HostBackingMemory, AWordNarrowerThanTheBusStallsEveryBeat) {
  gc::HostMemoryTiming t;
  t.bus_width_bytes = 16;
  t.memory_word_bytes = 16;
  const gc::Cycles wide = gc::HostBackingMemory(4096, t).burstCycles(0, 64, false);
  t.memory_word_bytes = 8;
  const gc::HostBackingMemory narrow(4096, t);
  EXPECT_EQ(narrow.burstCycles(0, 64, false), wide + (8u - 4u));
  EXPECT_EQ(narrow.burstCycles(8, 8, false), 1u + (1u + 1u + 1u) + 1u);  // one word, one beat
  t.memory_word_bytes = 0;                                               // as wide as the bus
  EXPECT_EQ(gc::HostBackingMemory(4096, t).burstCycles(0, 64, false), wide);
  t.memory_word_bytes = 32;  // wider than the bus: the bus is the limit
  EXPECT_EQ(gc::HostBackingMemory(4096, t).burstCycles(0, 64, false), wide);
  t.memory_word_bytes = 6;
  try {
    gc::HostBackingMemory bad(4096, t);
    FAIL();
  } catch (const gc::CacheConfigError& e) {
    EXPECT_STREQ(e.what(), "memory.word_bytes = 6 is not a power of two (or 0)");
  }
}

TEST(HostBackingMemory, BytesNeverWrittenReadAsZeroAndStatsCountBursts) {
  gc::HostBackingMemory m(1u << 20);
  std::vector<std::uint8_t> b(16, 0xff);
  m.peek(500000, b.data(), 16);
  EXPECT_EQ(b, std::vector<std::uint8_t>(16, 0));
  EXPECT_TRUE(m.bytes().empty());  // nothing committed by reading
  const std::uint8_t v[3] = {1, 2, 3};
  EXPECT_EQ(m.writeBurst(7, v, 3, {}), 1u + (1u + 2u + 1u) + 1u);
  std::uint8_t r[4];
  EXPECT_EQ(m.readBurst(6, r, 4, {}), 1u + (1u + 2u + 1u) + 1u);  // bytes 6..9: two beats
  EXPECT_EQ(r[0], 0);
  EXPECT_EQ(r[1], 1);
  EXPECT_EQ(r[3], 3);
  EXPECT_EQ(m.stats().read_bursts, 1u);
  EXPECT_EQ(m.stats().write_bytes, 3u);
  EXPECT_EQ(m.stats().write_cycles, 6u);
  m.poke(8, v, 1);
  EXPECT_EQ(m.stats().write_bursts, 1u);  // debug accesses are not counted
}

TEST(HostBackingMemory, BadTimingAndOutOfRangeAccesses) {
  gc::HostMemoryTiming t;
  t.bus_width_bytes = 12;
  try {
    gc::HostBackingMemory m(4096, t);
    FAIL();
  } catch (const gc::CacheConfigError& e) {
    EXPECT_STREQ(e.what(), "memory.bus_width_bytes = 12 is not a power of two in [1, 64]");
  }
  gc::HostBackingMemory m(4096);
  std::uint8_t b[8] = {};
  EXPECT_THROW(m.peek(4090, b, 8), std::out_of_range);
  EXPECT_THROW(m.writeBurst(4096, b, 1, {}), std::out_of_range);
  try {
    m.poke(4095, b, 2);
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(
        e.what(),
        "host backing memory: poke of 2 B at offset 4095 is beyond the capacity of 4096 B");
  }
}

}  // namespace
