#include "gleanmer/cache/cache_config.h"

#include <sstream>

namespace gleanmer::cache {

namespace {

bool isPowerOfTwo(std::uint32_t v) {
  return v != 0 && (v & (v - 1)) == 0;
}

}  // namespace

const config::Fields<CacheConfig>& CacheConfig::fields() {
  using C = CacheConfig;
  using config::ParamSpec;
  using nlohmann::json;
  static const config::Fields<C> f = {
      config::custom<C>(
          config::intParam("size_kb", 0, "KB", 0, 512, "paper: 44 KB Gaussian cache, 0 = none"),
          [](const C& c) { return json(c.capacity_bytes / 1024u); },
          [](C& c, const json& v) {
            c.capacity_bytes = static_cast<std::uint32_t>(v.get<std::uint64_t>() * 1024u);
          }),
      config::number<C>("line_bytes", &C::line_bytes, "bytes", kMinLineBytes, kMaxLineBytes,
                        "decision 0041: 64 B lines")
          .pow2(),
      config::custom<C>(
          config::intParam("ways", 0, "ways", 0, 65536,
                           "decision 0041: 11 ways (one 4 KB bank each), 0 = fully associative"),
          [](const C& c) { return json(c.ways == kFullyAssociative ? 0u : c.ways); },
          [](C& c, const json& v) {
            const auto ways = v.get<std::uint64_t>();
            c.ways = ways == 0 ? kFullyAssociative : static_cast<std::uint32_t>(ways);
          }),
      config::choice<C>("replacement", &C::replacement,
                        {{"lru", Replacement::kLru}, {"plru", Replacement::kTreePlru}},
                        "replacement policy"),
      config::choice<C>(
          "write_policy", &C::write_policy,
          {{"write_back", WritePolicy::kWriteBack}, {"write_through", WritePolicy::kWriteThrough}},
          "write policy"),
      config::flag<C>("write_allocate", &C::write_allocate, "a write miss fills the line"),
      config::number<C>("data_width_bytes", &C::data_width_bytes, "bytes", kMinDataWidthBytes,
                        kMaxDataWidthBytes,
                        "bytes per data-array word (power of two, at most a line): a hit of n "
                        "bytes reads ceil(n / width) words")
          .pow2()
          .plausible(4, 32,
                     "16 nm SRAM macros of a 4 KB way come 32 to 256 bits wide; 64 bits "
                     "(512 x 64) is the usual aspect for a 4 KB bank"),
      config::number<C>("banks", &C::banks, "words", 1, kMaxBanks,
                        "data-array words moved per cycle in parallel (power of two; banks x "
                        "width at most a line)")
          .pow2()
          .plausible(1, 4,
                     "a 6 mW chip reads one word of the hit way per cycle; 2-4 sub-banks "
                     "would double or quadruple the array's ports and periphery"),
      config::number<C>("tag_latency_cycles", &C::tag_latency_cycles, "cycles", 0, 1000,
                        "tag-array read and compare before the data array is read (phased "
                        "access)")
          .plausible(1, 2,
                     "an 11-way tag read and compare is one cycle at the chip's clock; a "
                     "second cycle if the compare is registered"),
      config::number<C>("data_latency_cycles", &C::data_latency_cycles, "cycles", 0, 1000,
                        "data-array access to the first word; further words stream one group "
                        "of banks per cycle")
          .plausible(1, 2,
                     "a 4 KB 16 nm SRAM macro reads in one cycle; two if its output is "
                     "registered"),
      config::choice<C>("uncached_access", &C::uncached_access,
                        {{"single", UncachedAccess::kSingle}, {"burst", UncachedAccess::kBurst}},
                        "with size_kb = 0: single = every bus word of a record is its own "
                        "single-beat transaction (an engine without a line buffer), burst = one "
                        "burst per access"),
  };
  return f;
}

namespace {

// Which ways a capacity of whole lines takes: the paper's design has one 4 KB bank per way, so
// capacity / 4 KB if that divides it, else the divisor of the line count nearest the ways asked.
std::string waysHint(const CacheConfig& c) {
  if (c.capacity_bytes % c.line_bytes != 0) return "";
  const std::uint64_t lines = c.capacity_bytes / c.line_bytes;
  std::uint64_t ways = 0;
  if (c.capacity_bytes % 4096 == 0 && 4096 % c.line_bytes == 0) {
    ways = c.capacity_bytes / 4096;
  } else {
    for (std::uint64_t w = 1; w <= lines; ++w) {
      if (lines % w != 0) continue;
      const auto dist = [&](std::uint64_t x) { return x > c.ways ? x - c.ways : c.ways - x; };
      if (ways == 0 || dist(w) < dist(ways)) ways = w;
    }
  }
  std::ostringstream os;
  os << "; set the ways with the size: " << ways << " way" << (ways == 1 ? "" : "s") << " of "
     << c.capacity_bytes / ways << " B fit";
  return os.str();
}

}  // namespace

std::string checkCacheConfig(const CacheConfig& c) {
  std::ostringstream os;
  if (!isPowerOfTwo(c.line_bytes)) {
    os << "cache.line_bytes = " << c.line_bytes << " is not a power of two";
  } else if (c.line_bytes < kMinLineBytes || c.line_bytes > kMaxLineBytes) {
    os << "cache.line_bytes = " << c.line_bytes << " is outside [" << kMinLineBytes << ", "
       << kMaxLineBytes << "]";
  } else if (!isPowerOfTwo(c.data_width_bytes) || c.data_width_bytes > c.line_bytes) {
    os << "cache.data_width_bytes = " << c.data_width_bytes
       << " is not a power of two of at most the " << c.line_bytes << "-byte line";
  } else if (!isPowerOfTwo(c.banks) || c.banks > kMaxBanks) {
    os << "cache.banks = " << c.banks << " is not a power of two in [1, " << kMaxBanks << "]";
  } else if (static_cast<std::uint64_t>(c.banks) * c.data_width_bytes > c.line_bytes) {
    os << "cache.banks x cache.data_width_bytes = " << c.banks << " x " << c.data_width_bytes
       << " B is wider than the " << c.line_bytes << "-byte line";
  } else if (c.ways == 0) {
    os << "cache.ways = 0: the associativity must be at least 1 (or fully associative)";
  } else if (c.ways == kFullyAssociative) {
    if (c.capacity_bytes % c.line_bytes != 0) {
      os << "cache.capacity_bytes = " << c.capacity_bytes << " is not a multiple of the "
         << c.line_bytes << "-byte line size";
    }
  } else {
    const std::uint64_t way_set = static_cast<std::uint64_t>(c.line_bytes) * c.ways;
    if (c.capacity_bytes % way_set != 0) {
      os << "cache.capacity_bytes = " << c.capacity_bytes
         << " is not a multiple of line size x ways (" << c.line_bytes << " B x " << c.ways << " = "
         << way_set << " B)" << waysHint(c);
    }
  }
  return os.str();
}

void validateCacheConfig(const CacheConfig& config) {
  const std::string err = checkCacheConfig(config);
  if (!err.empty()) throw CacheConfigError(err);
}

CacheGeometry cacheGeometry(const CacheConfig& config) {
  validateCacheConfig(config);
  CacheGeometry g;
  g.line_bytes = config.line_bytes;
  while ((1u << g.line_shift) < config.line_bytes)
    ++g.line_shift;
  while ((1u << g.word_shift) < config.data_width_bytes)
    ++g.word_shift;
  while ((1u << g.bank_shift) < config.banks)
    ++g.bank_shift;
  g.lines = config.capacity_bytes / config.line_bytes;
  if (g.lines == 0) return g;
  g.ways = config.ways == kFullyAssociative ? g.lines : config.ways;
  g.sets = g.lines / g.ways;
  return g;
}

Replacement parseReplacement(const std::string& name) {
  if (name == "lru") return Replacement::kLru;
  if (name == "plru") return Replacement::kTreePlru;
  throw CacheConfigError("cache.replacement = \"" + name + "\": expected \"lru\" or \"plru\"");
}

const char* replacementName(Replacement r) {
  return r == Replacement::kLru ? "lru" : "plru";
}

WritePolicy parseWritePolicy(const std::string& name) {
  if (name == "write_back") return WritePolicy::kWriteBack;
  if (name == "write_through") return WritePolicy::kWriteThrough;
  throw CacheConfigError("cache.write_policy = \"" + name +
                         "\": expected \"write_back\" or \"write_through\"");
}

const char* writePolicyName(WritePolicy w) {
  return w == WritePolicy::kWriteBack ? "write_back" : "write_through";
}

const char* uncachedAccessName(UncachedAccess a) {
  return a == UncachedAccess::kSingle ? "single" : "burst";
}

std::string describe(const CacheConfig& config) {
  const std::string err = checkCacheConfig(config);
  if (!err.empty()) return "invalid cache: " + err;
  const CacheGeometry g = cacheGeometry(config);
  if (g.lines == 0) return std::string("no cache, ") + uncachedAccessName(config.uncached_access);
  std::ostringstream os;
  if (config.capacity_bytes % 1024 == 0) {
    os << config.capacity_bytes / 1024 << " KB";
  } else {
    os << config.capacity_bytes << " B";
  }
  os << ", " << g.line_bytes << " B lines, ";
  if (g.sets == 1) {
    os << "fully associative (" << g.ways << " ways)";
  } else {
    os << g.ways << "-way, " << g.sets << " sets";
  }
  os << ", " << replacementName(config.replacement) << ", " << writePolicyName(config.write_policy)
     << ", " << (config.write_allocate ? "write allocate" : "no write allocate") << ", "
     << config.data_width_bytes << " B x " << config.banks
     << (config.banks == 1 ? " bank" : " banks") << " data words, tag " << config.tag_latency_cycles
     << " + data " << config.data_latency_cycles << " cycles";
  return os.str();
}

}  // namespace gleanmer::cache
