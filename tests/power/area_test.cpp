// Area model: each knob moves exactly its component; Fig. 7c steps come from the knobs.
#include <gtest/gtest.h>

#include <set>

#include "gleanmer/power/area_model.h"
#include "gleanmer/power/energy_table.h"

namespace gleanmer::power {
namespace {

const AreaModel& model() {
  static const AreaModel m = AreaModel::load(defaultTablesDir() / "area.json");
  return m;
}

// The components whose area differs between two architectures.
std::set<std::string> changed(const Architecture& a, const Architecture& b) {
  const AreaBreakdown x = model().evaluate(a);
  const AreaBreakdown y = model().evaluate(b);
  std::set<std::string> out;
  for (const ComponentArea& c : x.components) {
    if (c.totalMm2() != y.find(c.component)->totalMm2()) out.insert(c.component);
  }
  return out;
}

TEST(AreaModel, EachKnobMovesExactlyItsComponent) {
  const Architecture g = Architecture::gleanmer();
  Architecture a = g;
  a.cache_kb = 22;
  EXPECT_EQ(changed(g, a), std::set<std::string>{"cache"});
  a = g;
  a.number_format = gmmap::NumberFormat::kFloat32;
  EXPECT_EQ(changed(g, a), (std::set<std::string>{"fusion", "regression"}));
  a = g;
  a.ss_interleave_rows = 4;
  EXPECT_EQ(changed(g, a), std::set<std::string>{"ss"});
  a = g;
  a.fgbg_method = FgbgMethod::kSegments;
  EXPECT_EQ(changed(g, a), std::set<std::string>{"fgbg"});
  a = g;
  a.query_batch = 1;
  EXPECT_EQ(changed(g, a), std::set<std::string>{"regression"});
  a = g;
  a.glb_kb = 256;
  // The global buffer's size also sets the address width, hence the cache's tag bits.
  EXPECT_EQ(changed(g, a), (std::set<std::string>{"cache", "glb"}));
}

TEST(AreaModel, KnobsMoveInTheExpectedDirection) {
  const Architecture g = Architecture::gleanmer();
  Architecture a = g;
  a.cache_kb = 0;
  EXPECT_EQ(model().evaluate(a).find("cache")->sram_kb, 0);
  a = g;
  a.ss_interleave_rows = 4;
  EXPECT_NEAR(model().evaluate(a).find("ss")->sram_kb, 4 * model().evaluate(g).find("ss")->sram_kb,
              1e-9);
  a = g;
  a.fgbg_method = FgbgMethod::kSegments;
  EXPECT_GT(model().evaluate(a).find("fgbg")->sram_kb, 0);
  EXPECT_EQ(model().evaluate(g).find("fgbg")->sram_kb, 0);
  a = g;
  a.number_format = gmmap::NumberFormat::kFloat32;
  EXPECT_GT(model().evaluate(a).find("fusion")->logic_mm2,
            model().evaluate(g).find("fusion")->logic_mm2);
}

TEST(AreaModel, PartsSumToTheComponentAndTotals) {
  const AreaBreakdown b = model().evaluate(Architecture::gleanmer());
  double total = 0, accel = 0;
  for (const ComponentArea& c : b.components) {
    double parts = 0;
    for (const AreaPart& p : c.parts)
      parts += p.mm2;
    EXPECT_NEAR(parts, c.totalMm2(), 1e-12) << c.component;
    total += c.totalMm2();
    if (c.accelerator) accel += c.totalMm2();
  }
  EXPECT_NEAR(total, b.total_mm2, 1e-12);
  EXPECT_NEAR(accel, b.accelerator_mm2, 1e-12);
  // The SRAM total follows the buffers: 512 KB glb + 32 KB CPU SRAM + 44 KB cache + the rest.
  EXPECT_GT(b.sram_kb, 512 + 32 + 44);
}

TEST(AreaModel, Fig7cStepsAreComputedFromTheKnobs) {
  const std::vector<AreaStep> steps = model().fig7cSteps();
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0].reduction, 0);
  // Each step is the previous architecture with one knob changed, and the accelerator shrinks.
  EXPECT_EQ(changed(steps[0].arch, steps[1].arch), std::set<std::string>{"fgbg"});
  EXPECT_EQ(changed(steps[1].arch, steps[2].arch), std::set<std::string>{"ss"});
  EXPECT_EQ(changed(steps[2].arch, steps[3].arch), (std::set<std::string>{"fusion", "regression"}));
  for (std::size_t i = 1; i < steps.size(); ++i) {
    EXPECT_LT(steps[i].area.accelerator_mm2, steps[i - 1].area.accelerator_mm2);
    EXPECT_GT(steps[i].reduction, steps[i - 1].reduction);
  }
  EXPECT_NEAR(steps[3].area.accelerator_mm2,
              model().evaluate(Architecture::gleanmer()).accelerator_mm2, 1e-12);
}

TEST(Architecture, FromConfigReadsNestedFlatAndStringValues) {
  const auto cfg = nlohmann::json::parse(R"({
    "accel": {"number_format": "float32", "fgbg": {"method": "segments"},
              "cache.size_kb": "22", "regression": {"batch": 8}, "ss": {"slope": "exact"}},
    "bus.width_bytes": 4})");
  const Architecture a = Architecture::fromConfig(cfg);
  EXPECT_EQ(a.number_format, gmmap::NumberFormat::kFloat32);
  EXPECT_EQ(a.fgbg_method, FgbgMethod::kSegments);
  EXPECT_EQ(a.cache_kb, 22);
  EXPECT_EQ(a.query_batch, 8);
  EXPECT_EQ(a.ss_interleave_rows, 4);
  EXPECT_EQ(a.bus_width_bytes, 4);
  EXPECT_EQ(Architecture::fromConfig(nlohmann::json::object()).cache_kb, 44);
  EXPECT_THROW(Architecture::fromConfig(nlohmann::json::parse(R"({"accel.number_format":"f16"})")),
               std::invalid_argument);
  EXPECT_THROW(Architecture::fromConfig(nlohmann::json::parse(R"({"accel.cache.size_kb":"big"})")),
               std::invalid_argument);
  EXPECT_THROW(Architecture::fromConfig(nlohmann::json::parse(R"({"accel.regression.batch":1.5})")),
               std::invalid_argument);
}

TEST(Architecture, FromConfigChoicesTakeEitherNameAndNameBothInTheError) {
  const Architecture a = Architecture::fromConfig(nlohmann::json::parse(
      R"({"accel.number_format": "float19", "accel.fgbg.method": "gaussians",
          "accel.ss.slope": "approximate", "accel.ss.interleave_rows": 1})"));
  EXPECT_EQ(a.number_format, gmmap::NumberFormat::kFloat19);
  EXPECT_EQ(a.fgbg_method, FgbgMethod::kGaussians);
  EXPECT_EQ(a.ss_interleave_rows, 1);
  EXPECT_EQ(Architecture::fromConfig(nlohmann::json::parse(R"({"accel.ss.slope": "exact"})"))
                .ss_interleave_rows,
            4);
  const auto message = [](const char* config) {
    try {
      Architecture::fromConfig(nlohmann::json::parse(config));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"accel.number_format": "f16"})"),
            "config key accel.number_format: 'f16' is not float32 or float19");
  EXPECT_EQ(message(R"({"accel": {"fgbg": {"method": "rays"}}})"),
            "config key accel.fgbg.method: 'rays' is not segments or gaussians");
  EXPECT_EQ(message(R"({"accel.ss.slope": "fast"})"),
            "config key accel.ss.slope: 'fast' is not exact or approximate");
}

}  // namespace
}  // namespace gleanmer::power
