#include "gleanmer/accel/arithmetic_units.h"

#include <algorithm>

namespace gleanmer::accel {

const char* unitKindName(UnitKind kind) {
  static const char* const names[kUnitKinds] = {"add", "mul", "div", "sqrt", "exp", "cmp"};
  return names[static_cast<std::size_t>(kind)];
}

std::uint64_t resourceCycles(const ArithmeticUnits& u, const OperationProfile& op) {
  std::uint64_t cycles = 0;
  for (std::size_t t = 0; t < kUnitKinds; ++t) {
    if (op.ops[t] == 0) continue;
    // A pool of zero units is refused by the configuration; 1 keeps the formula total.
    const std::uint64_t units = std::max<std::uint32_t>(u.unit[t].count, 1);
    const std::uint64_t issue = std::uint64_t{op.ops[t]} * std::max<std::uint32_t>(u.unit[t].ii, 1);
    cycles = std::max(cycles, (issue + units - 1) / units);
  }
  return cycles;
}

std::uint64_t criticalPathCycles(const ArithmeticUnits& u, const OperationProfile& op) {
  std::uint64_t cycles = 0;
  for (std::size_t t = 0; t < kUnitKinds; ++t)
    cycles += std::uint64_t{op.depth[t]} * u.unit[t].latency;
  return cycles;
}

std::uint64_t operationCycles(const ArithmeticUnits& u, const OperationProfile& op,
                              gmmap::Count n) {
  if (n == 0) return 0;
  const std::uint64_t resource = resourceCycles(u, op);
  const std::uint64_t path = criticalPathCycles(u, op);
  if (op.chained) return n * std::max(resource, path);
  return n * resource + (path > resource ? path - resource : 0);
}

}  // namespace gleanmer::accel
