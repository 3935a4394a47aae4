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
      config::number<C>("hit_latency_cycles", &C::hit_latency_cycles, "cycles", 0, 1000,
                        "first cut: tag check + data array"),
  };
  return f;
}

std::string checkCacheConfig(const CacheConfig& c) {
  std::ostringstream os;
  if (!isPowerOfTwo(c.line_bytes)) {
    os << "cache.line_bytes = " << c.line_bytes << " is not a power of two";
  } else if (c.line_bytes < kMinLineBytes || c.line_bytes > kMaxLineBytes) {
    os << "cache.line_bytes = " << c.line_bytes << " is outside [" << kMinLineBytes << ", "
       << kMaxLineBytes << "]";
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
         << way_set << " B)";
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

std::string describe(const CacheConfig& config) {
  const std::string err = checkCacheConfig(config);
  if (!err.empty()) return "invalid cache: " + err;
  const CacheGeometry g = cacheGeometry(config);
  if (g.lines == 0) return "no cache";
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
     << ", " << (config.write_allocate ? "write allocate" : "no write allocate") << ", hit "
     << config.hit_latency_cycles << (config.hit_latency_cycles == 1 ? " cycle" : " cycles");
  return os.str();
}

}  // namespace gleanmer::cache
