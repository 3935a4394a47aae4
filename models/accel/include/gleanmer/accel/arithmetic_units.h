#pragma once
// The structural description of a construction engine's arithmetic, kernel-free: a pool of
// shared floating-point units (count, latency, initiation interval per kind) and, for each
// operation the engine performs, its operation counts per unit kind and its critical path (the
// units on its longest dependency chain, per kind). The cycles of an operation follow from both:
//
//   resource bound  = max over kinds t of ceil(ops_t * II_t / units_t)
//   critical path   = sum over kinds t of depth_t * latency_t
//   chained:  n * max(resource bound, critical path)      (the next instance needs this result)
//   streamed: n * resource bound + max(0, critical path - resource bound)
//             (independent instances issued back to back: the pipeline latency is paid once)
//
// The same unit counts size the engine's logic in the area table (power/tables/area.json
// "units"), and the operation counts are those of the energy recipes (power/tables/actions.json),
// so time, area and energy describe one datapath (docs/microarchitecture.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gleanmer/config/fields.h"
#include "gleanmer/gmmap/counters.h"

namespace gleanmer::accel {

// The kinds of shared unit. A comparison runs on a comparator, exp on its own unit (a table
// lookup and a short polynomial); integer bookkeeping is control logic, not a shared unit.
enum class UnitKind : std::uint8_t { kAdd, kMul, kDiv, kSqrt, kExp, kCmp };
inline constexpr std::size_t kUnitKinds = 6;
// "add", "mul", "div", "sqrt", "exp", "cmp": the generic op names of the energy recipes.
const char* unitKindName(UnitKind kind);

// Counts of operations (or of chain steps) per unit kind, indexed by UnitKind.
using OpCounts = std::array<std::uint32_t, kUnitKinds>;

struct UnitSpec {
  std::uint32_t count = 1;    // units of this kind in the engine
  std::uint32_t latency = 1;  // cycles from operands to result
  std::uint32_t ii = 1;       // cycles between two issues to one unit (1 = fully pipelined)
};

// One engine's pool of shared units, indexed by UnitKind.
struct ArithmeticUnits {
  std::array<UnitSpec, kUnitKinds> unit{};
  const UnitSpec& operator[](UnitKind k) const { return unit[static_cast<std::size_t>(k)]; }
  UnitSpec& operator[](UnitKind k) { return unit[static_cast<std::size_t>(k)]; }
};

// An operation of a construction engine: its energy recipe (component.action in actions.json),
// its operations per unit kind, its critical path per unit kind and how instances follow each
// other.
struct OperationProfile {
  const char* component;
  const char* action;
  OpCounts ops;
  OpCounts depth;
  bool chained;  // false: instances are independent and stream through the units
};

std::uint64_t resourceCycles(const ArithmeticUnits& u, const OperationProfile& op);
std::uint64_t criticalPathCycles(const ArithmeticUnits& u, const OperationProfile& op);
// Cycles of `n` instances of `op` on `u` (chained or streamed, as the profile says).
std::uint64_t operationCycles(const ArithmeticUnits& u, const OperationProfile& op, gmmap::Count n);

// The config keys of a pool (adders, adder_latency, adder_ii, multipliers, ...) for the kinds
// in `kinds`; `owner` names the engine in the descriptions.
template <class P>
config::Fields<P> arithmeticUnitFields(ArithmeticUnits P::*member, const std::vector<UnitKind>& kinds,
                                       const std::string& owner);

// The plausible ranges of a fp unit at 125 MHz (8 ns cycle) in a 16 nm process.

namespace detail {

struct UnitKindKeys {
  const char* count;      // key of the unit count
  const char* prefix;     // prefix of its latency and II keys
  const char* what;       // for descriptions
  double latency_lo, latency_hi;
  const char* latency_reason;
};

inline const UnitKindKeys& unitKindKeys(UnitKind k) {
  static const UnitKindKeys keys[kUnitKinds] = {
      {"adders", "adder", "fp adder", 1, 4,
       "an fp32 add takes about 1-1.5 ns in 16 nm: 1 cycle of 8 ns, up to 4 with a deep pipeline"},
      {"multipliers", "multiplier", "fp multiplier", 1, 4,
       "an fp32 multiply takes about 1.5-2 ns in 16 nm: 1 cycle of 8 ns, up to 4 pipelined"},
      {"dividers", "divider", "fp divider", 4, 30,
       "radix-4 SRT or Newton-Raphson over a 24-bit mantissa: 4 (several digits per 8 ns cycle) "
       "to 30 cycles (one radix-2 digit per cycle)"},
      {"sqrt_units", "sqrt", "fp square-root unit", 4, 30,
       "digit recurrence like the divider: 4 to 30 cycles"},
      {"exp_units", "exp", "fp exp unit", 4, 30,
       "range reduction, table and a degree-4 polynomial: 4 cycles pipelined to 30 iterative"},
      {"comparators", "comparator", "fp comparator", 1, 2,
       "a sign-magnitude integer compare: well inside one cycle"},
  };
  return keys[static_cast<std::size_t>(k)];
}

}  // namespace detail

template <class P>
config::Fields<P> arithmeticUnitFields(ArithmeticUnits P::*member, const std::vector<UnitKind>& kinds,
                                       const std::string& owner) {
  config::Fields<P> out;
  for (UnitKind k : kinds) {
    const detail::UnitKindKeys& keys = detail::unitKindKeys(k);
    const std::string what = keys.what;
    auto spec = [member, k](P& p) -> UnitSpec& { return (p.*member)[k]; };
    out.push_back(
        config::number<P>(keys.count, [spec](P& p) -> std::uint32_t& { return spec(p).count; },
                          "units", 1, 64,
                          what + "s shared by every operation of the " + owner +
                              " (sets cycles and area)")
            .plausible(1, 16,
                       "from one shared unit to one per operation on the widest step of the "
                       "engine's recipes"));
    out.push_back(config::number<P>(std::string(keys.prefix) + "_latency",
                                    [spec](P& p) -> std::uint32_t& { return spec(p).latency; },
                                    "cycles", 1, 64,
                                    what + " latency, operands to result (sets critical paths)")
                      .plausible(keys.latency_lo, keys.latency_hi, keys.latency_reason));
    out.push_back(
        config::number<P>(std::string(keys.prefix) + "_ii",
                          [spec](P& p) -> std::uint32_t& { return spec(p).ii; }, "cycles", 1, 64,
                          what + " initiation interval: cycles between two issues to one unit")
            .plausible(1, keys.latency_hi,
                       "1 when fully pipelined, up to the latency for an iterative unit"));
  }
  return out;
}

}  // namespace gleanmer::accel
