// The structural cost of the construction engines (arithmetic_units.h, construction_operations.h):
// resource bound, critical path, streamed and chained instances, and the unit counts and
// initiation intervals that move them.
#include <gtest/gtest.h>

#include "gleanmer/accel/arithmetic_units.h"
#include "gleanmer/accel/construction_operations.h"
#include "gleanmer/accel/cost_model.h"

using namespace gleanmer;
using namespace gleanmer::accel;

namespace {

// Every unit kind: one unit, latency 1, fully pipelined.
ArithmeticUnits unitPool() {
  ArithmeticUnits u;
  for (UnitSpec& s : u.unit)
    s = {1, 1, 1};
  return u;
}

}  // namespace

TEST(ConstructionCost, HalvingTheMultipliersDoublesAResourceBoundEigenDecomposition) {
  // 259 multiplications, 137 additions, 10 divisions, 18 square roots; the 9 Jacobi rotations
  // are 37 + 38 + 10 + 18 = 103 units deep at latency 1.
  ArithmeticUnits u = unitPool();
  u[UnitKind::kAdd].count = 8;
  u[UnitKind::kDiv].count = 2;
  u[UnitKind::kSqrt].count = 2;
  u[UnitKind::kMul].count = 4;
  EXPECT_EQ(resourceCycles(u, ops::kEigenDecomposition), 65u);  // ceil(259 / 4)
  EXPECT_EQ(criticalPathCycles(u, ops::kEigenDecomposition), 103u);
  EXPECT_EQ(operationCycles(u, ops::kEigenDecomposition, 1), 103u);  // path-bound
  u[UnitKind::kMul].count = 2;
  EXPECT_EQ(operationCycles(u, ops::kEigenDecomposition, 1), 130u);  // ceil(259 / 2)
  u[UnitKind::kMul].count = 1;
  EXPECT_EQ(operationCycles(u, ops::kEigenDecomposition, 1), 259u);
  EXPECT_EQ(operationCycles(u, ops::kEigenDecomposition, 3), 3u * 259u);  // chained
  // A slower square root lengthens the path: 18 of them on it.
  u[UnitKind::kMul].count = 8;
  u[UnitKind::kSqrt].latency = 10;
  EXPECT_EQ(operationCycles(u, ops::kEigenDecomposition, 1), 103u + 18u * 9u);
}

TEST(ConstructionCost, AnInitiationIntervalAboveOneSlowsEveryIssueToTheUnit) {
  ArithmeticUnits u = unitPool();
  u[UnitKind::kAdd].count = 8;
  u[UnitKind::kMul].count = 8;
  // A point evaluation: 11 multiplications on 8 multipliers = 2 cycles; with II 2, 22 issue
  // slots = 3 cycles.
  EXPECT_EQ(resourceCycles(u, ops::kPointEvaluation), 2u);
  u[UnitKind::kMul].ii = 2;
  EXPECT_EQ(resourceCycles(u, ops::kPointEvaluation), 3u);
  // An iterative divider (II = latency = 12) in a Cholesky: 6 divisions on one divider.
  u[UnitKind::kDiv] = {1, 12, 12};
  EXPECT_EQ(resourceCycles(u, ops::kFusionCholesky), 72u);
}

TEST(ConstructionCost, StreamedInstancesPayTheLatencyOnceChainedOnesEveryTime) {
  ArithmeticUnits u = unitPool();
  u[UnitKind::kAdd].count = 8;
  u[UnitKind::kMul].count = 8;
  u[UnitKind::kExp].latency = 4;
  // 54 point evaluations (a test's worth): resource 2, path 5 + 7 + 4 = 16.
  EXPECT_EQ(criticalPathCycles(u, ops::kPointEvaluation), 16u);
  EXPECT_EQ(operationCycles(u, ops::kPointEvaluation, 54), 54u * 2u + 14u);
  EXPECT_EQ(operationCycles(u, ops::kPointEvaluation, 0), 0u);
  // A Cholesky is chained (its factor feeds the next solve): 3 + 2 + 3 + 3 = 11 each.
  EXPECT_EQ(operationCycles(u, ops::kFusionCholesky, 4), 4u * 11u);
}

TEST(ConstructionCost, FusionCyclesFollowTheSharedPool) {
  const gmmap::HellingerCounters h{
      .unscented_tests = 10, .sigma_points = 180, .point_evaluations = 540,
      .eigen_decompositions = 5};
  const gmmap::FusionCounters pass{.moment_matches = 10};
  const gmmap::GaussianCounters g{.cholesky = 20, .transformed = 30};
  FusionCostParams p;
  const std::uint64_t base = fusionCycles(p, pass, {}, h, g);
  // Half the multipliers: every multiplier-bound step takes longer, nothing gets faster.
  FusionCostParams half = p;
  half.units[UnitKind::kMul].count = p.units[UnitKind::kMul].count / 2;
  EXPECT_GT(fusionCycles(half, pass, {}, h, g), base);
  // The eigen-decompositions alone: 5 chained, each max(ceil(259 / m), path).
  const std::uint64_t eig = operationCycles(p.units, ops::kEigenDecomposition, 5);
  EXPECT_EQ(fusionCycles(p, {}, {}, {.eigen_decompositions = 5}, {}), eig);
  EXPECT_EQ(eig, 5u * std::max<std::uint64_t>((259u + p.units[UnitKind::kMul].count - 1) /
                                                  p.units[UnitKind::kMul].count,
                                              criticalPathCycles(p.units, ops::kEigenDecomposition)));
}

TEST(ConstructionCost, EveryOperationUsesOnlyUnitsItsEngineDeclares) {
  // SF and FGBG declare no exp unit; a chain never holds more units of a kind than the
  // operation has operations of it, and every operation has a path.
  for (const OperationProfile* op : ops::all()) {
    const std::string engine = op->component;
    if (engine != "fusion") {
      EXPECT_EQ(op->ops[static_cast<std::size_t>(UnitKind::kExp)], 0u) << op->action;
    }
    // The unscented test's chain runs through its last point (a sigma point and its
    // evaluation, recipes of their own).
    OpCounts available = op->ops;
    if (op == &ops::kUnscentedTest) {
      for (std::size_t t = 0; t < kUnitKinds; ++t)
        available[t] += ops::kSigmaPoint.ops[t] + ops::kPointEvaluation.ops[t];
    }
    std::uint32_t path = 0;
    for (std::size_t t = 0; t < kUnitKinds; ++t) {
      EXPECT_LE(op->depth[t], available[t]) << engine << "." << op->action << " " << t;
      path += op->depth[t];
    }
    EXPECT_GT(path, 0u) << engine << "." << op->action;
  }
}
