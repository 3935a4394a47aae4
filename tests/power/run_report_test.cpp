// The report of `gleanmer-vp run --out DIR` (platform::writeRunReport): each phase's activity
// through the energy tables at its own corner, per-engine rows, energies that add up and that an
// independent evaluation of the written activity files reproduces, throughput as the accelerator
// measured it, the map and its accuracy, the plots, and identical bytes for identical runs.
#include "gleanmer/platform/run_report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include "gleanmer/platform/config.h"
#include "gleanmer/platform/power_architecture.h"
#include "gleanmer/platform/run_options.h"
#include "gleanmer/power/calibration.h"
#include "gleanmer/power/energy_model.h"
#include "gleanmer/power/energy_table.h"
#include "gleanmer/power/vocabulary.h"
#include "test_util.h"

using namespace gleanmer;
using namespace gleanmer::platform;
using gleanmer::power::testing::readJson;
using gleanmer::power::testing::readText;
using gleanmer::power::testing::scratchDir;
using nlohmann::json;

namespace {

RunOptions roomOptions(int frames, const std::filesystem::path& out) {
  RunOptions o;
  scenarios::SourceOptions s;
  s.scenario = "room";
  s.frames = frames;
  o.source = s;
  o.out_dir = out.string();
  return o;
}

double sumEngines(const json& phase) {
  double sum = 0;
  for (const json& e : phase.at("engines"))
    sum += e.at("energy_uj").get<double>();
  return sum;
}

std::set<std::string> engineNames(const json& phase) {
  std::set<std::string> names;
  for (const json& e : phase.at("engines"))
    names.insert(e.at("component").get<std::string>());
  return names;
}

double engineUj(const json& phase, const std::string& name, const char* part = "energy_uj") {
  for (const json& e : phase.at("engines"))
    if (e.at("component") == name) return e.at(part).get<double>();
  ADD_FAILURE() << "no engine row " << name;
  return 0;
}

// Evaluates an activity file as the report should have: its own corner, the calibration factor.
double independentEnergyUj(const std::filesystem::path& activity_file, const Config& config) {
  const power::Activity a = power::activityFromJson(readJson(activity_file));
  const power::Architecture arch = architectureOf(SocConfig::fromConfig(config));
  const power::EnergyTable t = power::loadEnergyTable(power::defaultCornerFile(a.domain()), arch);
  const power::Calibration cal = power::Calibration::load(power::defaultCalibrationFile());
  return power::evaluateEnergy(a, t, cal.factor(a.domain())).totalPj() * 1e-6;
}

}  // namespace

TEST(RunReport, RoomRunThroughTheEnergyModelAtEachCorner) {
  const auto dir = scratchDir("room");
  RunSummary s;
  const Config config;
  ASSERT_EQ(run(config, roomOptions(3, dir), &s), 0) << s.message;
  for (const char* f : {"report.json", "report.md", "power_per_engine.svg", "frame_time.svg",
                        "cache_hit_rate.svg", "cross_section.svg"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / f)) << f;
  }
  const json r = readJson(dir / "report.json");
  EXPECT_EQ(r.at("report_format"), "gleanmer-run-report/1");
  EXPECT_EQ(r.at("scenario"), "room");
  // The run took 3 of the room sequence's frames; the report knows the whole sequence's length
  // from the run's own source (the paper caveat), and so does the summary.
  EXPECT_EQ(r.at("throughput").at("frames").get<int>(), 3);
  EXPECT_EQ(r.at("throughput").at("sequence_frames").get<int>(), 1360);
  EXPECT_EQ(readJson(dir / "summary.json").at("frames").at("in_sequence").get<int>(), 1360);

  // Each phase at its own corner.
  const json& c = r.at("power").at("construction");
  const json& q = r.at("power").at("query");
  ASSERT_TRUE(c.is_object());
  ASSERT_TRUE(q.is_object());
  EXPECT_EQ(c.at("corner"), "construction");
  EXPECT_DOUBLE_EQ(c.at("vdd_v").get<double>(), 0.85);
  EXPECT_DOUBLE_EQ(c.at("freq_hz").get<double>(), 125e6);
  EXPECT_EQ(q.at("corner"), "query");
  EXPECT_DOUBLE_EQ(q.at("vdd_v").get<double>(), 0.95);
  EXPECT_DOUBLE_EQ(q.at("freq_hz").get<double>(), 250e6);
  EXPECT_DOUBLE_EQ(c.at("peripheral_idle_mw").get<double>(), 38);
  EXPECT_DOUBLE_EQ(q.at("peripheral_idle_mw").get<double>(), 85);

  for (const json* p : {&c, &q}) {
    const double e = p->at("energy_uj").get<double>();
    ASSERT_GT(e, 0);
    // Per-engine energies add up to the phase's energy; power = energy / simulated time.
    EXPECT_NEAR(sumEngines(*p), e, 1e-9 * e);
    EXPECT_NEAR(p->at("average_mw").get<double>() * p->at("seconds").get<double>() * 1e3, e,
                1e-9 * e);
    // Leakage is over the phase's simulated time: the phase's cycles at the corner's clock.
    EXPECT_NEAR(p->at("seconds").get<double>(),
                p->at("cycles").get<double>() / p->at("freq_hz").get<double>(), 1e-15);
    // The peripheral idle power is never in the chip's power.
    EXPECT_LT(p->at("average_mw").get<double>(), p->at("peripheral_idle_mw").get<double>());
  }
  // An independent evaluation of the written activity files gives the report's energies.
  const double ce = independentEnergyUj(dir / "activity_construction.json", config);
  const double qe = independentEnergyUj(dir / "activity_query.json", config);
  EXPECT_NEAR(c.at("energy_uj").get<double>(), ce, 1e-9 * ce);
  EXPECT_NEAR(q.at("energy_uj").get<double>(), qe, 1e-9 * qe);
  EXPECT_EQ(c.at("cycles").get<std::uint64_t>(), s.accel.construction_cycles);

  // Per-engine rows: every component of the tables, and the working engines cost energy.
  for (const char* name : {"cpu", "sram", "glb", "interconnect", "io", "depth_decoder", "ss", "sf",
                           "fgbg", "fusion", "rtree", "cache", "regression"}) {
    EXPECT_TRUE(engineNames(c).count(name)) << "construction row " << name;
    EXPECT_TRUE(engineNames(q).count(name)) << "query row " << name;
  }
  // The work is in the engines that did it (dynamic energy); the clock of the accelerator runs
  // through each phase, so every engine has clock energy in both.
  for (const char* name : {"depth_decoder", "ss", "sf", "fusion", "rtree"})
    EXPECT_GT(engineUj(c, name, "dynamic_uj"), engineUj(c, "regression", "dynamic_uj")) << name;
  EXPECT_GT(engineUj(q, "regression", "dynamic_uj"), engineUj(q, "ss", "dynamic_uj"));
  EXPECT_GT(engineUj(q, "ss", "clock_uj"), 0);

  // Throughput as the accelerator measured it; energy per frame / query from the phases.
  const json& t = r.at("throughput");
  EXPECT_EQ(t.at("frames").get<std::uint64_t>(), 3u);
  EXPECT_DOUBLE_EQ(t.at("fps").get<double>(), s.accel.construction_fps);
  EXPECT_DOUBLE_EQ(t.at("cps").get<double>(), s.accel.query_cps);
  EXPECT_EQ(t.at("queries").get<std::uint64_t>(), s.accel.query_coordinates);
  EXPECT_NEAR(t.at("energy_per_frame_uj").get<double>(), c.at("energy_uj").get<double>() / 3,
              1e-12);
  ASSERT_EQ(r.at("frames").at("cycles").size(), 3u);
  EXPECT_EQ(r.at("frames").at("cycles")[0].get<std::uint64_t>(), s.frames[0].cycles);

  // Cache per phase from the activity; map; accuracy; area; utilisation; paper rows.
  EXPECT_TRUE(r.at("caches").contains("construction"));
  EXPECT_TRUE(r.at("caches").contains("query"));
  EXPECT_EQ(r.at("map").at("buffer_bytes").get<std::uint64_t>(), s.accel.map_high_water_bytes);
  EXPECT_EQ(r.at("map").at("gaussians_occupied").get<std::uint64_t>(), s.accel.occupied);
  ASSERT_TRUE(r.at("accuracy").at("auc_ray").is_number());
  EXPECT_GT(r.at("accuracy").at("auc_ray").get<double>(), 0.5);
  EXPECT_LE(r.at("accuracy").at("auc_ray").get<double>(), 1.0);
  EXPECT_GT(r.at("accuracy").at("ray_labels").get<std::uint64_t>(), 1000u);
  EXPECT_GT(r.at("area").at("accelerator_mm2").get<double>(), 0);
  EXPECT_FALSE(r.at("utilisation").empty());
  std::set<std::string> rows;
  for (const json& p : r.at("paper"))
    rows.insert(p.at("metric").get<std::string>());
  EXPECT_TRUE(rows.count("construction power"));
  EXPECT_TRUE(rows.count("query throughput"));
  EXPECT_TRUE(rows.count("accuracy (ROC-AUC)"));
  EXPECT_EQ(r.at("config").at("accel").at("cache").at("size_kb"), 44);

  const std::string md = readText(dir / "report.md");
  EXPECT_NE(md.find("## Power breakdown per engine: construction"), std::string::npos);
  EXPECT_NE(md.find("## Power breakdown per engine: query"), std::string::npos);
  EXPECT_NE(md.find("![occupancy cross-section](cross_section.svg)"), std::string::npos);
  EXPECT_NE(readText(dir / "cross_section.svg").find("<rect x="), std::string::npos);
}

TEST(RunReport, ConfigKnobMovesTheReport) {
  // A smaller cache changes the cache's energy per access and area: the report follows the
  // effective config, not the defaults.
  const auto dir = scratchDir("cache22");
  RunSummary s;
  Config config;
  config.set("accel.cache.size_kb=22");
  ASSERT_EQ(run(config, roomOptions(1, dir), &s), 0) << s.message;
  const json r = readJson(dir / "report.json");
  EXPECT_EQ(r.at("config").at("accel").at("cache").at("size_kb"), 22);
  const json& c = r.at("power").at("construction");
  const double ce = independentEnergyUj(dir / "activity_construction.json", config);
  EXPECT_NEAR(c.at("energy_uj").get<double>(), ce, 1e-9 * ce);
  const double default_arch = independentEnergyUj(dir / "activity_construction.json", Config{});
  EXPECT_NE(ce, default_arch);  // the table resolved for 22 KB, not 44 KB
  double cache_kb = 0;
  for (const json& a : r.at("area").at("components"))
    if (a.at("component") == "cache") cache_kb = a.at("sram_kb").get<double>();
  EXPECT_GT(cache_kb, 22);
  EXPECT_LT(cache_kb, 23);
}

TEST(RunReport, IdenticalRunsGiveIdenticalBytes) {
  // Two processes of the same run: every output file is the same byte for byte, except the host
  // wall time and simulation speed (host-measured), which are masked.
  const auto a = scratchDir("a"), b = scratchDir("b");
  for (const auto& d : {a, b}) {
    const std::string cmd = std::string(GLEANMER_VP) + " run --scenario room --frames 2 --out " +
                            d.string() + " > " + (d / "log").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  auto masked = [](const std::filesystem::path& p) {
    json j = readJson(p);
    j["host"] = nullptr;
    return j.dump(2);
  };
  EXPECT_EQ(masked(a / "report.json"), masked(b / "report.json"));
  auto withoutHost = [](const std::string& md) {
    const auto h = md.find("\n## Host\n");
    const auto next = md.find("\n## ", h + 1);
    return h == std::string::npos ? md : md.substr(0, h) + md.substr(next);
  };
  EXPECT_EQ(withoutHost(readText(a / "report.md")), withoutHost(readText(b / "report.md")));
  for (const char* f : {"power_per_engine.svg", "frame_time.svg", "cache_hit_rate.svg",
                        "cross_section.svg", "activity_construction.json", "activity_query.json"}) {
    EXPECT_EQ(readText(a / f), readText(b / f)) << f;
    EXPECT_FALSE(readText(a / f).empty()) << f;
  }
}

TEST(RunReport, ScenarioNameFromTheSource) {
  RunSummary s;
  s.source = "scenario room";
  EXPECT_EQ(scenarioName(s), "room");
  s.source = "scenario /x/y/forest.json";
  EXPECT_EQ(scenarioName(s), "forest");
  s.source = "tum /data/freiburg";
  EXPECT_EQ(scenarioName(s), "");
}

TEST(RunReport, PhaseWithoutTimeIsAbsent) {
  // Kernel-free: a run without a query phase has no query power (not a zero).
  RunSummary s;
  s.source = "scenario room";
  s.accel.frames_done = 1;
  s.accel.construction_fps = 300;
  PhaseActivities acts{power::Activity("construction", 1000), power::Activity("query", 0)};
  acts.construction.add(power::vocab::kSsAccept, 100);
  s.frames_in_sequence = 1360;
  const power::RunReport r = makeRunReport(s, acts, Config{});
  EXPECT_EQ(r.throughput.sequence_frames, 1360u);  // from the summary, not from the scenario
  ASSERT_TRUE(r.construction.has_value());
  EXPECT_FALSE(r.query.has_value());
  EXPECT_EQ(r.construction->corner, "construction");
  EXPECT_GT(r.construction->energy_uj, 0);
  // Doubling one count changes exactly that engine's energy.
  PhaseActivities twice = acts;
  twice.construction.add(power::vocab::kSsAccept, 100);
  const power::RunReport r2 = makeRunReport(s, twice, Config{});
  for (std::size_t i = 0; i < r.construction->engines.size(); ++i) {
    const auto& e1 = r.construction->engines[i];
    const auto& e2 = r2.construction->engines[i];
    if (e1.component == "ss") {
      EXPECT_NEAR(e2.dynamic_uj, 2 * e1.dynamic_uj, 1e-15);
    } else {
      EXPECT_EQ(e1.energy_uj, e2.energy_uj) << e1.component;
    }
  }
}
