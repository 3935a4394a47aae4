// The shipped energy tables: they load for both corners and every architecture, every row has a
// provenance, derived rows follow their recipe and the scaling rule, the vocabulary header
// matches them, and malformed files give one-line errors naming the file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "chip_architecture.h"
#include "gleanmer/power/area_model.h"
#include "gleanmer/power/datapath.h"
#include "gleanmer/power/energy_table.h"
#include "gleanmer/power/table_error.h"
#include "gleanmer/power/vocabulary.h"
#include "test_util.h"

namespace gleanmer::power {
namespace {

using testing::copyTables;
using testing::readJson;
using testing::readText;
using testing::writeJson;
using testing::writeText;

std::vector<Architecture> architectures() {
  Architecture no_cache = chipArchitecture();
  no_cache.cache_kb = 0;
  Architecture small_cache = chipArchitecture();
  small_cache.cache_kb = 22;
  Architecture single = chipArchitecture();
  single.query_batch = 1;
  return {chipArchitecture(), baselineArchitecture(), no_cache, small_cache, single};
}

TEST(Tables, EveryRowHasAProvenanceForEveryCornerAndArchitecture) {
  const AreaModel area_model =
      AreaModel::load(defaultCornerFile("construction").parent_path() / "area.json");
  for (const char* corner : {"construction", "query"}) {
    for (const Architecture& arch : architectures()) {
      const EnergyTable t = loadEnergyTable(defaultCornerFile(corner), arch);
      const AreaBreakdown area = area_model.evaluate(arch);
      EXPECT_EQ(t.corner.name, corner);
      EXPECT_EQ(t.actions().size(), vocab::kAllActions.size());
      for (const auto& [k, e] : t.actions()) {
        EXPECT_FALSE(e.provenance.empty()) << k.component << "." << k.action;
        EXPECT_FALSE(e.derivation.empty()) << k.component << "." << k.action;
        EXPECT_FALSE(e.per.empty()) << k.component << "." << k.action;
        EXPECT_TRUE(std::isfinite(e.pj) && e.pj >= 0) << k.component << "." << k.action;
      }
      for (const auto& [k, s] : t.states()) {
        EXPECT_FALSE(s.provenance.empty()) << k.first;
        EXPECT_GE(s.leak_mw, 0);
        if (k.second == PowerState::kIdle) {
          // The idle state's clock is gated, unless the component is an accelerator engine
          // whose clock runs through the phase (accelerator-level gating, the chip's default).
          const double active = t.findState(k.first, PowerState::kActive)->clock_pj_per_cycle;
          const ComponentArea* component = area.find(k.first);
          ASSERT_NE(component, nullptr) << k.first;
          const bool engine_clock =
              arch.clock_gating == ClockGating::kAccelerator && component->accelerator;
          EXPECT_EQ(s.clock_pj_per_cycle, engine_clock ? active : 0) << k.first;
        }
      }
      EXPECT_FALSE(t.peripheral_provenance.empty());
      EXPECT_FALSE(t.scaling_provenance.empty());
    }
  }
}

TEST(Tables, CornersArePaperFiguresAndPeripheralIdleIsSeparate) {
  const EnergyTable c = loadEnergyTable(defaultCornerFile("construction"), chipArchitecture());
  const EnergyTable q = loadEnergyTable(defaultCornerFile("query"), chipArchitecture());
  EXPECT_EQ(c.corner.vdd_v, 0.85);
  EXPECT_EQ(c.corner.freq_hz, 125e6);
  EXPECT_EQ(q.corner.vdd_v, 0.95);
  EXPECT_EQ(q.corner.freq_hz, 250e6);
  EXPECT_EQ(c.peripheral_idle_mw, 38);
  EXPECT_EQ(q.peripheral_idle_mw, 85);
}

TEST(Tables, ScalingFollowsStillmakerBaasAndVddSquared) {
  const EnergyTable c = loadEnergyTable(defaultCornerFile("construction"), chipArchitecture());
  const EnergyTable q = loadEnergyTable(defaultCornerFile("query"), chipArchitecture());
  const double p45 = 1.103 * 0.81 - 0.362 * 0.9 + 0.2767;
  EXPECT_NEAR(c.node_factor, (0.2958 * 0.85 * 0.85 - 0.1241 * 0.85 + 0.03024) / p45, 1e-12);
  EXPECT_NEAR(q.node_factor, (0.2958 * 0.95 * 0.95 - 0.1241 * 0.95 + 0.03024) / p45, 1e-12);
  EXPECT_NEAR(c.wire_factor, (0.85 / 0.9) * (0.85 / 0.9), 1e-12);
  // A derived row is its recipe times the factor: ss.stage2_test = 1 fp32 div (7.1 x 3.7) +
  // 1 fp32 mult (3.7) + 3 fp32 add (0.9) + 1 fp32 compare (as a 32b add, 0.1) at 45 nm.
  const double stage2 = 7.1 * 3.7 + 3.7 + 3 * 0.9 + 0.1;
  EXPECT_NEAR(c.findAction("ss", "stage2_test")->pj_reference, stage2, 1e-9);
  EXPECT_NEAR(c.findAction("ss", "stage2_test")->pj, stage2 * c.node_factor, 1e-9);
  EXPECT_NEAR(q.findAction("ss", "stage2_test")->pj, stage2 * q.node_factor, 1e-9);
  // SRAM rule: 64-bit glb beat from a 32 KB bank = 10 pJ x (32/8)^0.5 = 20 pJ (Horowitz 32 KB).
  EXPECT_NEAR(c.findAction("glb", "read_beat")->pj_reference, 20.0, 1e-9);
  // Wires scale with Vdd^2 only: the beat energy ratio between corners is (0.95/0.85)^2.
  EXPECT_NEAR(
      q.findAction("interconnect", "read_beat")->pj / c.findAction("interconnect", "read_beat")->pj,
      (0.95 / 0.85) * (0.95 / 0.85), 1e-9);
}

TEST(Tables, ArchitectureKnobsMoveTheirRowsOnly) {
  const EnergyTable g =
      loadEnergyTable(defaultCornerFile("construction"), chipArchitecture());
  Architecture small = chipArchitecture();
  small.cache_kb = 22;
  const EnergyTable s = loadEnergyTable(defaultCornerFile("construction"), small);
  Architecture f32 = chipArchitecture();
  f32.number_format = gmmap::NumberFormat::kFloat32;
  const EnergyTable f = loadEnergyTable(defaultCornerFile("construction"), f32);
  for (const auto& [k, e] : g.actions()) {
    const double pj_small = s.findAction(k.component, k.action)->pj;
    const double pj_f32 = f.findAction(k.component, k.action)->pj;
    if (k.component == "cache") {
      if (k.action.find("word") != std::string::npos) {
        EXPECT_LT(pj_small, e.pj) << k.action;
      }
    } else {
      EXPECT_EQ(pj_small, e.pj) << k.component << "." << k.action;
    }
    if (k.component != "fusion" && k.component != "regression") {
      EXPECT_EQ(pj_f32, e.pj) << k.component << "." << k.action;
    }
  }
  // float32 arithmetic costs more than 19-bit.
  EXPECT_GT(f.findAction("regression", "evaluation")->pj,
            g.findAction("regression", "evaluation")->pj);
  EXPECT_GT(f.findAction("fusion", "point_evaluation")->pj,
            g.findAction("fusion", "point_evaluation")->pj);
}

// The clock density is the flip-flops of a mm2 of logic times the clocked share times the energy
// of one flip-flop's clock at the corner; a component's clock is its logic area times that.
TEST(Tables, ClockEnergyFollowsTheFlipFlopsOfTheLogic) {
  const EnergyTable c = loadEnergyTable(defaultCornerFile("construction"), chipArchitecture());
  const nlohmann::json ck = readJson(defaultCornerFile("construction"))["clock"];
  const double dff_mm2 = 4.522e-6 * 0.19;  // area.json: NanGate DFF_X1 x the 45 -> 16 nm factor
  const double expected = ck["register_area_share"].get<double>() / dff_mm2 *
                          ck["clocked_share"].get<double>() * ck["flip_flop_fj"].get<double>() *
                          1e-3 * c.node_factor;
  EXPECT_NEAR(c.clock_pj_per_cycle_per_logic_mm2, expected, 1e-9 * expected);
  const AreaBreakdown area =
      AreaModel::load(defaultCornerFile("construction").parent_path() / "area.json")
          .evaluate(chipArchitecture());
  const double ss_mm2 = area.find("ss")->logic_mm2;
  EXPECT_NEAR(c.findState("ss", PowerState::kActive)->clock_pj_per_cycle, ss_mm2 * expected,
              1e-9 * ss_mm2 * expected);

  // Twice the clocked share, twice the clock; a literal density is taken as it is.
  const auto dir = copyTables("clock");
  nlohmann::json j = readJson(dir / "construction.json");
  j["clock"]["clocked_share"] = 2 * ck["clocked_share"].get<double>();
  writeJson(dir / "construction.json", j);
  const EnergyTable c2 = loadEnergyTable(dir / "construction.json", chipArchitecture());
  EXPECT_NEAR(c2.clock_pj_per_cycle_per_logic_mm2, 2 * expected, 1e-9 * expected);
  j["clock"] = {{"pj_per_cycle_per_logic_mm2", 10}, {"provenance", "literal"}};
  writeJson(dir / "construction.json", j);
  const EnergyTable c3 = loadEnergyTable(dir / "construction.json", chipArchitecture());
  EXPECT_EQ(c3.clock_pj_per_cycle_per_logic_mm2, 10);
  EXPECT_NEAR(c3.findState("ss", PowerState::kActive)->clock_pj_per_cycle, ss_mm2 * 10, 1e-12);
}

// Engine-level gating clocks an accelerator engine only while it is busy; accelerator-level
// gating clocks it in every cycle of the phase. Components outside the accelerator keep their
// gated idle state either way.
TEST(Tables, ClockGatingDecidesTheIdleStatesClock) {
  Architecture engine = chipArchitecture();
  engine.clock_gating = ClockGating::kEngine;
  Architecture whole = chipArchitecture();
  whole.clock_gating = ClockGating::kAccelerator;
  for (const char* corner : {"construction", "query"}) {
    const EnergyTable e = loadEnergyTable(defaultCornerFile(corner), engine);
    const EnergyTable w = loadEnergyTable(defaultCornerFile(corner), whole);
    for (const char* comp : {"ss", "fusion", "rtree", "regression", "cache"}) {
      const double active = w.findState(comp, PowerState::kActive)->clock_pj_per_cycle;
      EXPECT_EQ(e.findState(comp, PowerState::kIdle)->clock_pj_per_cycle, 0) << comp;
      EXPECT_EQ(w.findState(comp, PowerState::kIdle)->clock_pj_per_cycle, active) << comp;
      EXPECT_EQ(e.findState(comp, PowerState::kActive)->clock_pj_per_cycle, active) << comp;
    }
    EXPECT_GT(w.findState("ss", PowerState::kIdle)->clock_pj_per_cycle, 0);
    EXPECT_EQ(w.findState("cpu", PowerState::kIdle)->clock_pj_per_cycle, 0);
  }
}

TEST(Tables, OverridesReplaceARowWithTheirProvenance) {
  const auto dir = copyTables("override");
  nlohmann::json c = readJson(dir / "construction.json");
  c["overrides"] = nlohmann::json::array(
      {{{"component", "ss"}, {"action", "accept"}, {"pj", 4.25}, {"provenance", "synthesis X"}}});
  writeJson(dir / "construction.json", c);
  const EnergyTable t = loadEnergyTable(dir / "construction.json", chipArchitecture());
  EXPECT_EQ(t.findAction("ss", "accept")->pj, 4.25);
  EXPECT_EQ(t.findAction("ss", "accept")->provenance, "synthesis X");
}

TEST(Vocabulary, HeaderAndActionsFileAgree) {
  const DatapathLibrary lib = DatapathLibrary::load(defaultTablesDir() / "actions.json");
  std::set<std::pair<std::string, std::string>> file;
  for (const ActionRecipe& r : lib.actions())
    file.insert({r.component, r.action});
  std::set<std::pair<std::string, std::string>> header;
  for (const ActionName& n : vocab::kAllActions)
    header.insert({n.component, n.action});
  EXPECT_EQ(file, header);
  std::set<std::string> comps(vocab::kAllComponents.begin(), vocab::kAllComponents.end());
  for (const auto& [c, a] : file)
    EXPECT_TRUE(comps.count(c)) << c;
}

// --- malformed files: one line naming the file and the key ---

std::string loadError(const std::filesystem::path& corner) {
  try {
    loadEnergyTable(corner, chipArchitecture());
  } catch (const TableError& e) {
    return e.what();
  }
  return "no error";
}

void expectOneLine(const std::string& msg, const std::string& file, const std::string& key) {
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_NE(msg.find(file), std::string::npos) << msg;
  EXPECT_NE(msg.find(key), std::string::npos) << msg;
}

TEST(MalformedTables, SyntaxErrorNamesTheFile) {
  const auto dir = copyTables("syntax");
  std::string text = readText(dir / "construction.json");
  text.insert(text.find("\"corner\""), "{,");
  writeText(dir / "construction.json", text);
  const std::string msg = loadError(dir / "construction.json");
  expectOneLine(msg, (dir / "construction.json").string(), "parse error");
}

TEST(MalformedTables, MissingKeyIsNamed) {
  const auto dir = copyTables("missing");
  nlohmann::json c = readJson(dir / "construction.json");
  c["corner"].erase("vdd_v");
  writeJson(dir / "construction.json", c);
  expectOneLine(loadError(dir / "construction.json"), "construction.json", "corner.vdd_v: missing");
}

TEST(MalformedTables, WrongTypeIsNamed) {
  const auto dir = copyTables("type");
  nlohmann::json c = readJson(dir / "construction.json");
  c["peripheral_idle"]["mw"] = "38";
  writeJson(dir / "construction.json", c);
  expectOneLine(loadError(dir / "construction.json"), "construction.json",
                "peripheral_idle.mw: expected a number");
}

TEST(MalformedTables, UnknownOpInARecipeNamesTheActionsFile) {
  const auto dir = copyTables("op");
  nlohmann::json a = readJson(dir / "actions.json");
  for (auto& r : a["actions"])
    if (r["component"] == "ss" && r["action"] == "accept") r["ops"]["fp32_ad"] = 1;
  writeJson(dir / "actions.json", a);
  expectOneLine(loadError(dir / "construction.json"), "actions.json",
                "actions.ss.accept.ops.fp32_ad: unknown primitive or macro");
}

TEST(MalformedTables, UnknownBufferAndQuantityAreNamed) {
  const auto dir = copyTables("buffer");
  nlohmann::json a = readJson(dir / "actions.json");
  for (auto& r : a["actions"])
    if (r["component"] == "glb" && r["action"] == "read_beat") r["sram"][0]["buffer"] = "glbx";
  writeJson(dir / "actions.json", a);
  expectOneLine(loadError(dir / "construction.json"), "actions.json",
                "actions.glb.read_beat.sram[0].buffer: unknown buffer 'glbx'");
  for (auto& r : a["actions"])
    if (r["component"] == "glb" && r["action"] == "read_beat") {
      r["sram"][0]["buffer"] = "glb_bank";
      r["sram"][0]["bits"] = "bus_bitz";
    }
  writeJson(dir / "actions.json", a);
  expectOneLine(loadError(dir / "construction.json"), "actions.json",
                "actions.glb.read_beat.sram[0].bits: unknown architecture quantity 'bus_bitz'");
}

TEST(MalformedTables, MissingStateRowAndBadOverrideAreNamed) {
  const auto dir = copyTables("state");
  nlohmann::json c = readJson(dir / "construction.json");
  nlohmann::json kept = nlohmann::json::array();
  for (const auto& s : c["states"])
    if (!(s["component"] == "ss" && s["state"] == "idle")) kept.push_back(s);
  c["states"] = kept;
  writeJson(dir / "construction.json", c);
  expectOneLine(loadError(dir / "construction.json"), "construction.json",
                "states: missing row for ss idle");
  c = readJson(dir / "construction.json");
  c["states"].push_back(
      {{"component", "ss"}, {"state", "sleeping"}, {"leak_mw", 0}, {"clock_pj_per_cycle", 0}});
  writeJson(dir / "construction.json", c);
  expectOneLine(loadError(dir / "construction.json"), "construction.json", "states[");
  c = readJson(defaultCornerFile("construction"));
  c["overrides"] = nlohmann::json::array(
      {{{"component", "ss"}, {"action", "nope"}, {"pj", 1}, {"provenance", "x"}}});
  writeJson(dir / "construction.json", c);
  expectOneLine(loadError(dir / "construction.json"), "construction.json", "overrides[0]");
}

TEST(MalformedTables, MissingUnitAreaIsNamed) {
  const auto dir = copyTables("unit");
  nlohmann::json a = readJson(dir / "area.json");
  a["units_um2"].erase("fp19_mul");
  writeJson(dir / "area.json", a);
  expectOneLine(loadError(dir / "construction.json"), "area.json", "units_um2.fp19_mul");
}

TEST(MalformedTables, ClockParameterOutsideItsPlausibleRangeIsNamed) {
  const auto dir = copyTables("clockrange");
  nlohmann::json c = readJson(dir / "construction.json");
  c["clock"]["clocked_share"] = 1.5;
  writeJson(dir / "construction.json", c);
  expectOneLine(loadError(dir / "construction.json"), "construction.json",
                "clock.clocked_share: 1.5 is outside its plausible range [0.2, 1]");
  c["clock"]["clocked_share"] = 0.5;
  c["clock"]["plausible"].erase("flip_flop_fj");
  writeJson(dir / "construction.json", c);
  expectOneLine(loadError(dir / "construction.json"), "construction.json",
                "clock.plausible.flip_flop_fj: missing");
}

TEST(MalformedTables, MissingFileIsNamed) {
  const auto dir = copyTables("nofile");
  std::filesystem::remove(dir / "actions.json");
  expectOneLine(loadError(dir / "construction.json"), "actions.json", "cannot open file");
}

}  // namespace
}  // namespace gleanmer::power
