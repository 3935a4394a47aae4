// Area model: each knob moves exactly its component; Fig. 7c steps come from the knobs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <set>

#include "chip_architecture.h"
#include "gleanmer/power/area_model.h"
#include "gleanmer/power/energy_table.h"
#include "gleanmer/power/table_error.h"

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
  const Architecture g = chipArchitecture();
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
  const Architecture g = chipArchitecture();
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
  const AreaBreakdown b = model().evaluate(chipArchitecture());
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

// The gate count is the logic over one NAND2 cell at 16 nm, and grows with the logic it counts.
TEST(AreaModel, GateCountIsTheLogicInNand2Cells) {
  const AreaBreakdown chip = model().evaluate(chipArchitecture());
  const double nand2_mm2 = 0.798e-6 * 0.19;
  EXPECT_NEAR(chip.gate_equivalents, chip.logic_mm2 / nand2_mm2, 1e-6 * chip.gate_equivalents);
  EXPECT_GT(chip.gate_equivalents, 1e6);  // a chip of some million gates, as the paper's 3.2 M
  Architecture wide = chipArchitecture();
  wide.structure["accel.ss.pixels_per_cycle"] = 2;
  const AreaBreakdown w = model().evaluate(wide);
  EXPECT_NEAR(w.gate_equivalents - chip.gate_equivalents, (w.logic_mm2 - chip.logic_mm2) / nand2_mm2,
              1e-6 * chip.gate_equivalents);
  EXPECT_GT(w.gate_equivalents, chip.gate_equivalents);
}

TEST(AreaModel, FullyAssociativeCacheIsOneSetOfEveryLine) {
  // accel.cache.ways = 0 resolves to all 704 lines of the 44 KB cache as ways of one set.
  Architecture fa = chipArchitecture();
  fa.cache_ways = 44 * 1024 / 64;
  EXPECT_EQ(fa.cacheSets(), 1);
  Architecture set_assoc = fa;
  set_assoc.cache_ways = 11;
  // One set: the tag holds every address bit above the line offset.
  EXPECT_GT(fa.cacheTagBits(), set_assoc.cacheTagBits());
  EXPECT_GT(fa.bufferKb("cache_tag"), set_assoc.bufferKb("cache_tag"));
  const AreaBreakdown b = model().evaluate(fa);
  EXPECT_TRUE(std::isfinite(b.total_mm2));
  EXPECT_GT(b.find("cache")->totalMm2(), model().evaluate(set_assoc).find("cache")->totalMm2());
}

TEST(AreaModel, Fig7cStepsAreComputedFromTheKnobs) {
  const std::vector<AreaStep> steps = model().fig7cSteps(chipArchitecture());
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
  EXPECT_NEAR(steps[3].area.accelerator_mm2, model().evaluate(chipArchitecture()).accelerator_mm2,
              1e-12);
}

// A table whose rtree component takes its copies and its shared units from structure keys.
AreaModel structuralModel(const std::string& rtree_row) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("gleanmer_area_structure_" + std::to_string(::getpid()) + ".json");
  nlohmann::json j = nlohmann::json::parse(std::ifstream(defaultTablesDir() / "area.json"));
  j["actions_file"] = (defaultTablesDir() / "actions.json").string();
  for (auto& c : j["components"])
    if (c["component"] == "rtree") c = nlohmann::json::parse(rtree_row);
  std::ofstream(path) << j.dump();
  AreaModel m = AreaModel::load(path);
  std::filesystem::remove(path);
  return m;
}

// The interconnect's register slices and multiplexers follow the bus width, and the cache's read
// path its data-array word and banks; nothing else moves.
TEST(AreaModel, BusWidthAndCacheWordMoveTheirComponents) {
  const Architecture g = chipArchitecture();
  ASSERT_EQ(g.bus_width_bytes, 8);
  Architecture narrow = g;
  narrow.bus_width_bytes = 4;
  EXPECT_EQ(changed(g, narrow), std::set<std::string>{"interconnect"});
  EXPECT_LT(model().evaluate(narrow).find("interconnect")->logic_mm2,
            model().evaluate(g).find("interconnect")->logic_mm2);
  // 8 -> 4 bytes: bus_wire_bits 64 + 8 + 4 = 76 -> 32 + 4 + 4 = 40, two slices and two muxes
  // per bit at 45 nm, scaled 0.19, with the logic overhead (x 2).
  const double per_bit = (2 * 4.522 + 2 * 1.862) * 1e-6 * 0.19 * 2.0;
  EXPECT_NEAR(model().evaluate(g).find("interconnect")->logic_mm2 -
                  model().evaluate(narrow).find("interconnect")->logic_mm2,
              36 * per_bit, 1e-12);
  Architecture word = g;
  word.structure["accel.cache.data_width_bytes"] = 16;
  EXPECT_EQ(changed(g, word), std::set<std::string>{"cache"});
  EXPECT_GT(model().evaluate(word).find("cache")->logic_mm2,
            model().evaluate(g).find("cache")->logic_mm2);
  Architecture banks = g;
  banks.structure["accel.cache.banks"] = 2;
  EXPECT_EQ(changed(g, banks), std::set<std::string>{"cache"});
}

// The cache's data-array word energy follows accel.cache.data_width_bytes (bytes x 8 bits of
// the way's SRAM).
TEST(AreaModel, CacheWordEnergyFollowsTheDataWidth) {
  const Architecture g = chipArchitecture();
  Architecture half = g;
  half.structure["accel.cache.data_width_bytes"] = 4;
  const EnergyTable a = loadEnergyTable(defaultCornerFile("construction"), g);
  const EnergyTable b = loadEnergyTable(defaultCornerFile("construction"), half);
  for (const char* action : {"read_word", "write_word", "fill_word", "writeback_word"}) {
    SCOPED_TRACE(action);
    EXPECT_NEAR(b.findAction("cache", action)->pj, a.findAction("cache", action)->pj / 2, 1e-12);
    EXPECT_GT(a.findAction("cache", action)->pj, 0);
  }
}

TEST(AreaModel, CopiesAndSharedUnitsFollowTheStructuralKeys) {
  const AreaModel m = structuralModel(
      R"({"component": "rtree", "provenance": "test",
          "datapaths": [{"action": "entry_test", "copies": "accel.test.lanes"}],
          "units": [{"unit": "fp_mul", "count": "accel.test.multipliers"}]})");
  Architecture a = chipArchitecture();
  a.structure["accel.test.lanes"] = 2;  // beside the chip's keys the real rows name
  a.structure["accel.test.multipliers"] = 1;
  const double base = m.evaluate(a).find("rtree")->logic_mm2;
  a.structure["accel.test.lanes"] = 4;
  const double lanes4 = m.evaluate(a).find("rtree")->logic_mm2;
  a.structure["accel.test.multipliers"] = 3;
  const double muls3 = m.evaluate(a).find("rtree")->logic_mm2;
  // Doubling the lanes doubles the lanes' part; two more multipliers add two multipliers'
  // area (rtree's datapath is float32) with the table's scaling and overhead.
  const AreaBreakdown b = m.evaluate(a);
  double lane_part = 0;
  for (const AreaPart& p : b.find("rtree")->parts)
    if (p.name == "entry_test") lane_part = p.mm2;
  EXPECT_NEAR(lanes4 - base, lane_part / 2, 1e-12);
  EXPECT_GT(lane_part, 0);
  EXPECT_NEAR(muls3 - lanes4, 2 * 7700e-6 * 0.19 * 2.0, 1e-9);
}

TEST(AreaModel, UnknownStructureKeyIsATableError) {
  const AreaModel m = structuralModel(
      R"({"component": "rtree", "provenance": "test",
          "units": [{"unit": "fp_mul", "count": "accel.test.missing"}]})");
  EXPECT_THROW(m.evaluate(Architecture::gleanmer()), TableError);
  EXPECT_THROW(structuralModel(R"({"component": "rtree", "provenance": "test",
          "units": [{"unit": "fp_teleport", "count": 1}]})"),
               TableError);
}

double partMm2(const AreaBreakdown& b, const std::string& component, const std::string& part) {
  double mm2 = 0;
  for (const AreaPart& p : b.find(component)->parts)
    if (p.name == part) mm2 += p.mm2;
  return mm2;
}

TEST(AreaModel, TheRtreeEntryTestLanesFollowTheirKey) {
  Architecture a = chipArchitecture();
  a.structure["accel.rtree.box_test_lanes"] = 4;
  const double lanes4 = partMm2(model().evaluate(a), "rtree", "entry_test");
  a.structure["accel.rtree.box_test_lanes"] = 2;
  const double lanes2 = partMm2(model().evaluate(a), "rtree", "entry_test");
  EXPECT_GT(lanes2, 0);
  EXPECT_NEAR(lanes4, 2 * lanes2, 1e-15);
  // One lane: six fp32 compares (32b add area) with the table's scaling and overhead.
  a.structure["accel.rtree.box_test_lanes"] = 1;
  EXPECT_NEAR(partMm2(model().evaluate(a), "rtree", "entry_test"), 6 * 137e-6 * 0.19 * 2.0, 1e-12);
}

TEST(AreaModel, AnIterativeVolumeUnitSharesOneUnitPerOperationType) {
  Architecture a = chipArchitecture();
  a.structure["accel.rtree.volume_pipelined"] = 1;
  const AreaBreakdown pipelined = model().evaluate(a);
  a.structure["accel.rtree.volume_pipelined"] = 0;
  const AreaBreakdown iterative = model().evaluate(a);
  EXPECT_GT(partMm2(pipelined, "rtree", "volume_eval"), 0);
  EXPECT_EQ(partMm2(iterative, "rtree", "volume_eval"), 0);
  EXPECT_GT(partMm2(iterative, "rtree", "fp32_sqrt units"), 0);
  EXPECT_LT(iterative.find("rtree")->logic_mm2, pipelined.find("rtree")->logic_mm2);
}

TEST(AreaModel, TheRegressionDatapathFollowsUnitsAndPipelining) {
  Architecture a = chipArchitecture();
  auto logic = [&](double units, bool pipelined) {
    a.structure["accel.regression.units"] = units;
    a.structure["accel.regression.pipelined"] = pipelined ? 1 : 0;
    return model().evaluate(a).find("regression")->logic_mm2;
  };
  // The units' part (evaluation datapath or shared units, and the gates) scales with the count;
  // the per-coordinate box and finalisation do not.
  const double p1 = logic(1, true), p2 = logic(2, true), p4 = logic(4, true);
  EXPECT_GT(p2, p1);
  EXPECT_NEAR(p4 - p2, 2 * (p2 - p1), 1e-12);
  const double i1 = logic(1, false), i2 = logic(2, false);
  EXPECT_GT(i2, i1);
  // An iterative unit (one unit per operation type) is smaller than a pipelined one.
  EXPECT_LT(i1, p1);
  EXPECT_LT(i2 - i1, p2 - p1);
  a.structure["accel.regression.pipelined"] = 0;
  a.structure["accel.regression.units"] = 1;
  const AreaBreakdown b = model().evaluate(a);
  EXPECT_EQ(partMm2(b, "regression", "evaluation"), 0);
  // The generic fp ops take the regression's datapath format (19-bit on the chip).
  EXPECT_GT(partMm2(b, "regression", "fp19_mul units"), 0);
  EXPECT_GT(partMm2(b, "regression", "fp32_mul units"), 0);
}

TEST(AreaModel, TheBatchRegistersFollowTheBatch) {
  Architecture a = chipArchitecture();
  a.query_batch = 1;
  const AreaBreakdown b1 = model().evaluate(a);
  a.query_batch = 16;
  const AreaBreakdown b16 = model().evaluate(a);
  a.query_batch = 64;
  const AreaBreakdown b64 = model().evaluate(a);
  // 8 bytes (the two partial sums) per batch slot.
  EXPECT_NEAR(b16.find("regression")->sram_kb - b1.find("regression")->sram_kb, 15 * 8 / 1024.0,
              1e-12);
  EXPECT_GT(b64.find("regression")->sram_mm2, b16.find("regression")->sram_mm2);
  EXPECT_EQ(b16.find("regression")->logic_mm2, b1.find("regression")->logic_mm2);
}

TEST(AreaModel, AConditionOnAStructureKeyNeedsTheKey) {
  const AreaModel m = structuralModel(
      R"({"component": "rtree", "provenance": "test",
          "units": [{"unit": "fp_mul", "count": 1, "when": {"accel.test.flag": "true"}}]})");
  Architecture a = chipArchitecture();
  a.structure["accel.test.flag"] = 1;
  EXPECT_GT(m.evaluate(a).find("rtree")->logic_mm2, 0);
  a.structure["accel.test.flag"] = 0;
  EXPECT_EQ(m.evaluate(a).find("rtree")->logic_mm2, 0);
  a.structure.erase("accel.test.flag");
  EXPECT_THROW(m.evaluate(a), TableError);
  EXPECT_THROW(structuralModel(R"({"component": "rtree", "provenance": "test",
          "units": [{"unit": "fp_mul", "count": 1, "when": {"nodot": "true"}}]})"),
               TableError);
}

}  // namespace
}  // namespace gleanmer::power
