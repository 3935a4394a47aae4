// The construction engines' structural description seen from the power tables: the operation
// counts their cycles are charged for are those of the energy recipes, and their area follows
// the same unit counts and pixel pipelines.
#include <gtest/gtest.h>

#include <string>

#include "chip_architecture.h"
#include "gleanmer/accel/construction_operations.h"
#include "gleanmer/platform/config.h"
#include "gleanmer/platform/power_architecture.h"
#include "gleanmer/power/area_model.h"
#include "gleanmer/power/datapath.h"
#include "gleanmer/power/energy_table.h"

namespace gleanmer::power {
namespace {

using accel::kUnitKinds;
using accel::UnitKind;

const DatapathLibrary& library() {
  static const DatapathLibrary l = DatapathLibrary::load(defaultTablesDir() / "actions.json");
  return l;
}

const AreaModel& area() {
  static const AreaModel m = AreaModel::load(defaultTablesDir() / "area.json");
  return m;
}

// Expanded float32 primitives per unit kind; integer primitives are control, not a shared unit.
accel::OpCounts byKind(const power::OpCounts& primitives) {
  accel::OpCounts out{};
  for (const auto& [op, n] : primitives) {
    if (op.rfind("int", 0) == 0) continue;
    bool known = false;
    for (std::size_t t = 0; t < kUnitKinds; ++t) {
      const std::string suffix = std::string("_") + accel::unitKindName(static_cast<UnitKind>(t));
      if (op.size() > suffix.size() &&
          op.compare(op.size() - suffix.size(), suffix.size(), suffix) == 0) {
        out[t] += static_cast<std::uint32_t>(n);
        known = true;
      }
    }
    EXPECT_TRUE(known) << "primitive " << op << " runs on no unit kind";
  }
  return out;
}

Architecture archWith(const std::string& assignment) {
  platform::Config c;
  c.set(assignment);
  return platform::architectureOf(platform::SocConfig::fromConfig(c));
}

double logicOf(const Architecture& a, const std::string& component) {
  return area().evaluate(a).find(component)->logic_mm2;
}

TEST(ConstructionStructure, OperationCountsAreThoseOfTheEnergyRecipes) {
  // The exp unit runs the recipes' exp macro: one exp op for the time model, the macro's
  // polynomial for the energy model.
  const accel::OpCounts exp_ops =
      byKind(library().expand(nlohmann::json{{"exp", 1}}, gmmap::NumberFormat::kFloat32, "test"));
  for (const accel::OperationProfile* op : accel::ops::all()) {
    const ActionRecipe* recipe = library().findAction(op->component, op->action);
    ASSERT_NE(recipe, nullptr) << op->component << "." << op->action;
    const accel::OpCounts energy =
        byKind(library().expand(recipe->ops, gmmap::NumberFormat::kFloat32, op->action));
    accel::OpCounts time = op->ops;
    const std::uint32_t exps = time[static_cast<std::size_t>(UnitKind::kExp)];
    time[static_cast<std::size_t>(UnitKind::kExp)] = 0;
    for (std::size_t t = 0; t < kUnitKinds; ++t)
      time[t] += exps * exp_ops[t];
    for (std::size_t t = 0; t < kUnitKinds; ++t) {
      EXPECT_EQ(time[t], energy[t]) << op->component << "." << op->action << " "
                                    << accel::unitKindName(static_cast<UnitKind>(t));
    }
  }
}

TEST(ConstructionStructure, FusionLogicIsItsDeclaredUnits) {
  // Eight more multipliers add eight fp19 multipliers (the chip's fusion format) with the
  // table's 16 nm scaling (0.19) and control overhead (x 2); a divider 1.5 multipliers.
  const Architecture chip = chipArchitecture();
  const double mul_mm2 = 1640e-6 * 1.1875 * 0.19 * 2.0;
  EXPECT_NEAR(logicOf(archWith("accel.fusion.multipliers=16"), "fusion") - logicOf(chip, "fusion"),
              8 * mul_mm2, 1e-9);
  EXPECT_NEAR(logicOf(archWith("accel.fusion.dividers=3"), "fusion") - logicOf(chip, "fusion"),
              1.5 * mul_mm2, 1e-9);
  // Latencies and initiation intervals set time, not area.
  EXPECT_EQ(logicOf(archWith("accel.fusion.divider_latency=20"), "fusion"),
            logicOf(chip, "fusion"));
  // SF's pool is float32.
  EXPECT_NEAR(logicOf(archWith("accel.sf.multipliers=5"), "sf") - logicOf(chip, "sf"),
              7700e-6 * 0.19 * 2.0, 1e-9);
  EXPECT_GT(logicOf(archWith("accel.fgbg.adders=8"), "fgbg"), logicOf(chip, "fgbg"));
}

TEST(ConstructionStructure, PixelPipelinesAreCopies) {
  const Architecture chip = chipArchitecture();
  // The decoder is all pixel pipelines: twice the pixels per cycle, twice the logic.
  EXPECT_NEAR(logicOf(archWith("accel.decoder.pixels_per_cycle=2"), "depth_decoder"),
              2 * logicOf(chip, "depth_decoder"), 1e-12);
  // SS: every datapath but the one segment writer is copied.
  double writer = 0;
  const AreaBreakdown breakdown = area().evaluate(chip);
  for (const AreaPart& p : breakdown.find("ss")->parts)
    if (p.name == "segment_emitted") writer = p.mm2;
  const double ss1 = logicOf(chip, "ss");
  EXPECT_NEAR(logicOf(archWith("accel.ss.pixels_per_cycle=3"), "ss"), writer + 3 * (ss1 - writer),
              1e-12);
}

TEST(ConstructionStructure, ASecondFrameInFlightCostsASecondLocalGaussianBuffer) {
  const Architecture chip = archWith("accel.frame_pipeline_depth=1");
  const Architecture two = archWith("accel.frame_pipeline_depth=2");
  EXPECT_DOUBLE_EQ(two.bufferKb("local_gaussians"), 2 * chip.bufferKb("local_gaussians"));
  EXPECT_DOUBLE_EQ(two.bufferKb("local_nodes"), chip.bufferKb("local_nodes"));
  const AreaBreakdown one_area = area().evaluate(chip);
  const AreaBreakdown two_area = area().evaluate(two);
  EXPECT_NEAR(two_area.find("fusion")->sram_kb - one_area.find("fusion")->sram_kb,
              chip.bufferKb("local_gaussians"), 1e-9);
  EXPECT_DOUBLE_EQ(two_area.find("fusion")->logic_mm2, one_area.find("fusion")->logic_mm2);
}

TEST(ConstructionStructure, ImpossibleStructuresAreRefused) {
  platform::Config c;
  for (const char* bad : {"accel.fusion.multipliers=0", "accel.fusion.divider_latency=0",
                          "accel.fusion.exp_ii=0", "accel.sf.adders=0", "accel.fgbg.comparators=0",
                          "accel.ss.pixels_per_cycle=0", "accel.fusion.adders=1.5",
                          "accel.frame_pipeline_depth=0", "accel.frame_pipeline_depth=5"}) {
    EXPECT_THROW(c.set(bad), platform::ConfigError) << bad;
  }
  EXPECT_THROW(c.set("accel.sf.exp_units=1"), platform::ConfigError);  // SF has no exp unit
}

}  // namespace
}  // namespace gleanmer::power
