#pragma once
// Configuration of the Gaussian cache (docs/cache.md "Geometry and policies").
//
// The default is the chip's 44 KB cache as 11 ways x 64 sets x 64-byte lines (one 4 KB SRAM bank
// per way, power-of-two sets: decision 0041). Every field is a knob of the VP's config, described
// once in CacheConfig::fields() (key, unit, range, doc); the platform nests it as accel.cache.*
// and calls checkCacheConfig() when the configuration is loaded.

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "gleanmer/config/fields.h"

namespace gleanmer::cache {

// Cycles of the requester's clock (the engine that makes the access). Never nanoseconds.
using Cycles = std::uint64_t;

// Who makes an access (R-tree engine, fusion engine, regression unit, ...): a small integer the
// caller chooses, < kMaxRequesters. Counters are kept per id.
using RequesterId = std::uint32_t;
inline constexpr RequesterId kMaxRequesters = 256;

// Suggested ids for the chip's requesters (the engines may use others).
namespace requester {
inline constexpr RequesterId kRTreeEngine = 0;
inline constexpr RequesterId kFusionEngine = 1;
inline constexpr RequesterId kRegressionUnit = 2;
inline constexpr RequesterId kFirmware = 3;
}  // namespace requester

enum class Replacement {
  kLru,       // true LRU: the least recently accessed way of the set
  kTreePlru,  // tree pseudo-LRU: one bit per internal node of a binary tree over the ways
};
enum class WritePolicy {
  kWriteBack,     // writes stay in the line (dirty) until it is evicted or flushed
  kWriteThrough,  // every write also goes to the backing memory; lines are never dirty
};

// `ways` value meaning "one set holding every line".
inline constexpr std::uint32_t kFullyAssociative = std::numeric_limits<std::uint32_t>::max();

inline constexpr std::uint32_t kMinLineBytes = 4;
inline constexpr std::uint32_t kMaxLineBytes = 4096;  // a line fill is one AXI burst: <= 4 KB
inline constexpr std::uint32_t kMinDataWidthBytes = 1;
inline constexpr std::uint32_t kMaxDataWidthBytes = 512;
inline constexpr std::uint32_t kMaxBanks = 64;

// How a disabled cache (capacity 0) reaches the backing memory.
enum class UncachedAccess {
  kBurst,   // each access is one burst at its own size
  kSingle,  // each bus word of an access is its own single-beat transaction
};

struct CacheConfig {
  std::uint32_t capacity_bytes = 44u * 1024u;  // data capacity; 0 = no cache
  std::uint32_t line_bytes = 64;               // power of two in [4, 4096]
  std::uint32_t ways = 11;  // associativity (1 = direct mapped), or kFullyAssociative
  Replacement replacement = Replacement::kLru;
  WritePolicy write_policy = WritePolicy::kWriteBack;
  bool write_allocate = true;  // a write miss fills the line (else: writes around it)
  // Data and tag arrays (docs/cache.md "Timing"). The data array of a way is read and written in
  // words of data_width_bytes; `banks` words move per cycle in parallel. A phased access: the
  // tag array first (tag_latency_cycles), then the hit way's data array (data_latency_cycles to
  // the first word, then one cycle per further group of `banks` words).
  std::uint32_t data_width_bytes = 8;     // power of two, <= line_bytes
  std::uint32_t banks = 1;                // power of two
  std::uint32_t tag_latency_cycles = 1;   // tag read and compare
  std::uint32_t data_latency_cycles = 1;  // data-array access to the first word
  UncachedAccess uncached_access = UncachedAccess::kSingle;

  // size_kb (capacity in KB), line_bytes, ways (0 = fully associative), replacement,
  // write_policy, write_allocate, data_width_bytes, banks, tag_latency_cycles,
  // data_latency_cycles, uncached_access.
  static const config::Fields<CacheConfig>& fields();
};

// The resolved geometry of a valid configuration.
struct CacheGeometry {
  std::uint32_t lines = 0;  // capacity / line size (0 = no cache)
  std::uint32_t sets = 0;   // lines / ways (any positive integer: decision 0041)
  std::uint32_t ways = 0;   // resolved associativity (kFullyAssociative -> lines)
  std::uint32_t line_bytes = 0;
  std::uint32_t line_shift = 0;  // log2(line_bytes)
  std::uint32_t word_shift = 0;  // log2(data_width_bytes)
  std::uint32_t bank_shift = 0;  // log2(banks)
};

// A configuration that cannot be built. what() is one line naming the field.
class CacheConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Empty if `config` is valid, else a one-line reason ("cache.line_bytes = 48 is not a power of
// two").
std::string checkCacheConfig(const CacheConfig& config);
// Throws CacheConfigError with checkCacheConfig()'s message.
void validateCacheConfig(const CacheConfig& config);
// The geometry of a valid configuration (validates first).
CacheGeometry cacheGeometry(const CacheConfig& config);

// Names used in configs and reports: "lru" | "plru", "write_back" | "write_through".
// The parsers throw CacheConfigError naming the accepted values.
Replacement parseReplacement(const std::string& name);
const char* replacementName(Replacement r);
WritePolicy parseWritePolicy(const std::string& name);
const char* writePolicyName(WritePolicy w);
const char* uncachedAccessName(UncachedAccess a);  // "burst" | "single"

// Data-array cycles of the words [in_line, in_line + n) of one line (n > 0): the words touched,
// in groups of `banks` per cycle.
inline std::uint32_t arrayCycles(const CacheGeometry& g, std::uint32_t in_line, std::uint32_t n) {
  const std::uint32_t word_mask = (1u << g.word_shift) - 1;
  const std::uint32_t words = ((in_line & word_mask) + n + word_mask) >> g.word_shift;
  return (words + (1u << g.bank_shift) - 1) >> g.bank_shift;
}

// One-line description, e.g. "44 KB, 64 B lines, 11-way, 64 sets, lru, write_back, write
// allocate, 8 B x 1 bank data words, tag 1 + data 1 cycles" (or "no cache, single").
std::string describe(const CacheConfig& config);

}  // namespace gleanmer::cache
