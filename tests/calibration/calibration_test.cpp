// The structural calibration and the validation table against a fake model whose figures are
// analytic functions of its --set values (fake_model.cpp): the fit recovers known parameters,
// stops at a range end (flagged) when a target is out of reach, keeps integers integers, resumes
// from its cached runs; bad specs are refused with one line naming the file and the key; the
// validation table marks fitted and predicted figures and computes ratios.
#include "gleanmer/calibration/calibration.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gleanmer/calibration/validation.h"
#include "gleanmer/config/config.h"

namespace gleanmer::calibration {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir =
      fs::temp_directory_path() / ("gleanmer_calibration_" + std::string(info->name()) + "_" +
                                   name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

fs::path writeJson(const fs::path& p, const nlohmann::json& j) {
  std::ofstream(p) << j.dump(2);
  return p;
}

// fake.lanes: integer, plausible 1..16; fake.latency: float, plausible 0.5..4; fake.free: no
// plausible range.
const config::ParamRegistry& registry() {
  static const config::ParamRegistry r = [] {
    config::ParamRegistry reg;
    config::ParamSpec lanes = config::intParam("fake.lanes", 2, "", 1, 64, "lanes");
    lanes.plausible_min = 1;
    lanes.plausible_max = 16;
    lanes.plausible_reason = "a few lanes";
    config::ParamSpec latency = config::floatParam("fake.latency", 1, "cycles", 0.1, 10, "latency");
    latency.plausible_min = 0.5;
    latency.plausible_max = 4;
    latency.plausible_reason = "a short pipeline";
    reg.add(lanes);
    reg.add(latency);
    reg.add(config::intParam("fake.free", 1, "", 0, 10, "no plausible range"));
    for (int i = 0; i < 6; ++i) {
      config::ParamSpec p = config::intParam("fake.extra" + std::to_string(i), 1, "", 0, 10, "x");
      p.plausible_min = 0;
      p.plausible_max = 10;
      p.plausible_reason = "any";
      reg.add(p);
    }
    return reg;
  }();
  return r;
}

// Figures of the fake model: fps 100 * lanes, construction mW 1 + latency, batch ratio 5.
nlohmann::json figures(double fps_target) {
  return {{"format", "gleanmer-paper-figures/1"},
          {"figures",
           {{{"id", "room.fps"},
             {"scene", "room"},
             {"metric", "fps"},
             {"value", fps_target},
             {"unit", "fps"},
             {"source", "Fig. 8"}},
            {{"id", "room.construction_mw"},
             {"scene", "room"},
             {"metric", "construction_mw"},
             {"value", 2.5},
             {"unit", "mW"},
             {"source", "Fig. 8"}},
            {{"id", "room.batch_cps"},
             {"scene", "room"},
             {"kind", "ratio"},
             {"metric", "cps"},
             {"set", nlohmann::json::object()},
             {"over", {{"accel.regression.batch", 1}}},
             {"range", {4, 10}},
             {"unit", "x"},
             {"source", "Fig. 7b"}},
            {{"id", "city.fps"},
             {"scene", "city"},
             {"metric", "fps"},
             {"value", 88},
             {"unit", "fps"},
             {"source", "Fig. 8"}}}}};
}

struct Fixture {
  fs::path dir;
  fs::path figures_file;
  fs::path spec_file;
  CalibrateCommandOptions options;
  std::ostringstream out, err;
  Fixture(const std::string& name, nlohmann::json spec, double fps_target = 400) {
    dir = scratch(name);
    figures_file = writeJson(dir / "figures.json", figures(fps_target));
    spec["format"] = "gleanmer-calibration-spec/1";
    spec_file = writeJson(dir / "spec.json", spec);
    options.spec = spec_file.string();
    options.out = dir / "fit";
    options.figures = figures_file.string();
    options.runner.command = {GLEANMER_FAKE_MODEL, "--scenario", "{scenario}", "--out", "{out}"};
    options.runner.jobs = 2;
  }
  int run() { return runCalibrateCommand(options, registry(), out, err); }
  nlohmann::json result() const { return readJson(options.out / "calibration.json"); }
};

const nlohmann::json kTwoTargets = {
    {"parameters", {"fake.lanes", "fake.latency"}},
    {"targets", {"room.fps", {{"figure", "room.construction_mw"}, {"weight", 2}}}},
    {"max_points", 80}};

TEST(Calibrate, RecoversKnownParametersInsideTheirRanges) {
  Fixture f("fit", kTwoTargets);
  ASSERT_EQ(f.run(), 0) << f.err.str();
  const auto j = f.result();
  ASSERT_EQ(j["parameters"].size(), 2u);
  EXPECT_EQ(j["parameters"][0]["key"], "fake.lanes");
  EXPECT_TRUE(j["parameters"][0]["value"].is_number_integer());
  EXPECT_EQ(j["parameters"][0]["value"].get<int>(), 4);
  EXPECT_NEAR(j["parameters"][1]["value"].get<double>(), 1.5, 0.01);
  EXPECT_FALSE(j["parameters"][0]["model_gap"].get<bool>());
  EXPECT_FALSE(j["parameters"][1]["model_gap"].get<bool>());
  EXPECT_EQ(j["parameters"][0]["plausible_min"].get<double>(), 1);
  EXPECT_EQ(j["parameters"][0]["plausible_max"].get<double>(), 16);
  ASSERT_EQ(j["targets"].size(), 2u);
  EXPECT_NEAR(j["targets"][0]["model"].get<double>(), 400, 1e-9);
  EXPECT_EQ(j["targets"][0]["paper_min"].get<double>(), 400);
  EXPECT_NEAR(j["targets"][0]["residual"].get<double>(), 0, 1e-9);
  EXPECT_NEAR(j["targets"][1]["model"].get<double>(), 2.5, 0.01);
  EXPECT_EQ(j["targets"][1]["weight"].get<double>(), 2);
  EXPECT_GT(j["runs"].get<int>(), 2);
  EXPECT_EQ(j["runs"].get<int>(), j["points"].get<int>());  // one run per point: no ratio target
  const std::string md = f.out.str();
  EXPECT_NE(md.find("| fake.lanes | 4 |"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(f.options.out / "calibration.md"));
}

TEST(Calibrate, UnreachableTargetEndsAtTheRangeEndAndIsFlagged) {
  // fps 5000 needs 50 lanes; the plausible range ends at 16.
  Fixture f("gap", {{"parameters", {"fake.lanes"}}, {"targets", {"room.fps"}}}, 5000);
  ASSERT_EQ(f.run(), 0) << f.err.str();
  const auto j = f.result();
  EXPECT_EQ(j["parameters"][0]["value"].get<int>(), 16);
  EXPECT_TRUE(j["parameters"][0]["model_gap"].get<bool>());
  EXPECT_EQ(j["parameters"][0]["at_end"], "max");
  EXPECT_NEAR(j["targets"][0]["model"].get<double>(), 1600, 1e-9);
  EXPECT_LT(j["targets"][0]["residual"].get<double>(), -1);
  EXPECT_NE(readJson(f.options.out / "calibration.json").dump().find("model_gap"),
            std::string::npos);
  std::ifstream md(f.options.out / "calibration.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("yes (at max)"), std::string::npos);
}

TEST(Calibrate, IntegerParametersStayIntegers) {
  Fixture f("int", kTwoTargets);
  ASSERT_EQ(f.run(), 0) << f.err.str();
  std::size_t points = 0;
  for (const auto& e : fs::recursive_directory_iterator(f.options.out / "runs")) {
    if (e.path().filename() != "point.json") continue;
    const auto p = readJson(e.path());
    const std::string lanes = p["settings"]["fake.lanes"];
    EXPECT_EQ(lanes.find_first_not_of("0123456789"), std::string::npos) << lanes;
    ++points;
  }
  EXPECT_EQ(points, f.result()["points"].get<std::size_t>());
}

TEST(Calibrate, RatioTargetsRunBothSettingsPerPoint) {
  Fixture f("ratio", {{"parameters", {"fake.latency"}},
                      {"targets", {"room.construction_mw", "room.batch_cps"}}});
  ASSERT_EQ(f.run(), 0) << f.err.str();
  const auto j = f.result();
  EXPECT_EQ(j["runs"].get<int>(), 2 * j["points"].get<int>());
  EXPECT_NEAR(j["targets"][1]["model"].get<double>(), 5, 1e-9);  // batch 16 over 1
  EXPECT_EQ(j["targets"][1]["residual"].get<double>(), 0);       // inside 4..10
}

TEST(Calibrate, ResumeUsesTheCachedPoints) {
  Fixture f("resume", kTwoTargets);
  ASSERT_EQ(f.run(), 0) << f.err.str();
  const auto first = f.result();
  EXPECT_EQ(first["runs_cached"].get<int>(), 0);
  ASSERT_EQ(f.run(), 0) << f.err.str();
  const auto second = f.result();
  EXPECT_EQ(second["runs_executed"].get<int>(), 0);
  EXPECT_EQ(second["runs_cached"], first["runs"]);
  EXPECT_EQ(second["parameters"], first["parameters"]);
}

TEST(Calibrate, FittedValuesLoadAsAConfigurationFile) {
  Fixture f("write", kTwoTargets);
  f.options.write = (f.dir / "fitted.json").string();
  ASSERT_EQ(f.run(), 0) << f.err.str();
  const auto j = readJson(f.options.write);
  EXPECT_TRUE(j.contains("$provenance"));
  config::Config c(registry());
  c.loadFile(f.options.write);
  EXPECT_EQ(c.getInt("fake.lanes"), 4);
  EXPECT_NEAR(c.getDouble("fake.latency"), 1.5, 0.01);
  EXPECT_EQ(c.sourceOf("fake.lanes"), f.options.write);
}

TEST(Calibrate, StructureIsHeldFixedInEveryRunAndWrittenWithTheFit) {
  // fake.free = 2 doubles the fake fps: 400 fps now needs 2 lanes, not 4.
  nlohmann::json spec = kTwoTargets;
  spec["structure"] = {{"fake.free", 2}};
  Fixture f("structure", spec);
  f.options.write = (f.dir / "fitted.json").string();
  ASSERT_EQ(f.run(), 0) << f.err.str();
  const auto j = f.result();
  EXPECT_EQ(j["parameters"][0]["value"].get<int>(), 2);
  EXPECT_EQ(j["structure"]["fake.free"].get<int>(), 2);
  EXPECT_NE(f.out.str().find("Structure held fixed: `fake.free=2`"), std::string::npos)
      << f.out.str();
  config::Config c(registry());
  c.loadFile(f.options.write);
  EXPECT_EQ(c.getInt("fake.free"), 2);
  EXPECT_EQ(c.getInt("fake.lanes"), 2);
}

TEST(Calibrate, DiscreteValuesAreTheOnlyOnesRun) {
  // fps 400 needs 4 lanes; with only powers of two offered the fit runs none but them.
  Fixture f("discrete", {{"parameters", {{{"key", "fake.lanes"}, {"values", {1, 2, 4, 8, 16}}}}},
                         {"targets", {"room.fps"}}});
  f.options.write = (f.dir / "fitted.json").string();
  ASSERT_EQ(f.run(), 0) << f.err.str();
  const auto j = f.result();
  EXPECT_EQ(j["parameters"][0]["value"].get<int>(), 4);
  EXPECT_EQ(j["parameters"][0]["plausible_min"].get<double>(), 1);
  EXPECT_EQ(j["parameters"][0]["plausible_max"].get<double>(), 16);
  EXPECT_FALSE(j["parameters"][0]["model_gap"].get<bool>());
  for (const auto& e : fs::directory_iterator(f.options.out / "runs" / "points")) {
    const std::string name = e.path().filename().string();
    const std::string lanes = name.substr(name.find("fake.lanes-") + 11);
    EXPECT_TRUE(lanes == "1" || lanes == "2" || lanes == "4" || lanes == "8" || lanes == "16")
        << name;
  }
  config::Config c(registry());
  c.loadFile(f.options.write);
  EXPECT_EQ(c.getInt("fake.lanes"), 4);
  // The end of the list is the end of the range: 16 lanes cannot reach 5000 fps.
  Fixture g("discretegap",
            {{"parameters", {{{"key", "fake.lanes"}, {"values", {2, 8, 16}}}}},
             {"targets", {"room.fps"}}},
            5000);
  ASSERT_EQ(g.run(), 0) << g.err.str();
  EXPECT_EQ(g.result()["parameters"][0]["value"].get<int>(), 16);
  EXPECT_EQ(g.result()["parameters"][0]["at_end"], "max");
}

void expectRefused(Fixture& f, const std::string& key, const std::string& what) {
  EXPECT_EQ(f.run(), 120);
  const std::string e = f.err.str();
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  EXPECT_NE(e.find(f.spec_file.string() + ": " + key), std::string::npos) << e;
  EXPECT_NE(e.find(what), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(f.options.out / "calibration.json"));
}

TEST(Calibrate, MoreThanSixParametersRefused) {
  nlohmann::json params = {"fake.lanes"};
  for (int i = 0; i < 6; ++i)
    params.push_back("fake.extra" + std::to_string(i));
  Fixture f("seven", {{"parameters", params}, {"targets", {"room.fps"}}});
  expectRefused(f, "parameters", "at most 6");
}

TEST(Calibrate, NonRoomTargetRefused) {
  Fixture f("city", {{"parameters", {"fake.lanes"}}, {"targets", {"room.fps", "city.fps"}}});
  expectRefused(f, "targets[1]", "Room figures only");
}

TEST(Calibrate, UnknownFigureRefused) {
  Fixture f("unknownfig", {{"parameters", {"fake.lanes"}}, {"targets", {"room.nope"}}});
  expectRefused(f, "targets[0]", "unknown figure id 'room.nope'");
}

TEST(Calibrate, UnknownKeyAndKeyWithoutPlausibleRangeRefused) {
  Fixture a("unknownkey", {{"parameters", {"fake.nope"}}, {"targets", {"room.fps"}}});
  expectRefused(a, "parameters[0]", "unknown configuration key 'fake.nope'");
  Fixture b("norange", {{"parameters", {"fake.lanes", "fake.free"}}, {"targets", {"room.fps"}}});
  expectRefused(b, "parameters[1]", "no declared plausible range");
}

TEST(Calibrate, BadStructureRefused) {
  Fixture a("structurerange", {{"parameters", {"fake.lanes"}},
                               {"targets", {"room.fps"}},
                               {"structure", {{"fake.free", 99}}}});
  expectRefused(a, "structure.fake.free", "fake.free");
  Fixture b("structurefitted", {{"parameters", {"fake.lanes"}},
                                {"targets", {"room.fps"}},
                                {"structure", {{"fake.lanes", 3}}}});
  expectRefused(b, "structure.fake.lanes", "also fitted");
  Fixture c("structureratio", {{"parameters", {"fake.lanes"}},
                               {"targets", {"room.batch_cps"}},
                               {"structure", {{"accel.regression.batch", 8}}}});
  expectRefused(c, "structure.accel.regression.batch", "unknown");
}

TEST(Calibrate, BadDiscreteValuesRefused) {
  Fixture a("valuesrange", {{"parameters", {{{"key", "fake.lanes"}, {"values", {1, 32}}}}},
                            {"targets", {"room.fps"}}});
  expectRefused(a, "parameters[0].values[1]", "outside the plausible range");
  Fixture b("valuesorder", {{"parameters", {{{"key", "fake.lanes"}, {"values", {4, 2}}}}},
                            {"targets", {"room.fps"}}});
  expectRefused(b, "parameters[0].values[1]", "ascending");
  Fixture c("valuesstart",
            {{"parameters", {{{"key", "fake.lanes"}, {"values", {2, 4}}, {"start", 3}}}},
             {"targets", {"room.fps"}}});
  expectRefused(c, "parameters[0].start", "not one of the values");
  Fixture d("valuesint", {{"parameters", {{{"key", "fake.lanes"}, {"values", {2, 2.5}}}}},
                          {"targets", {"room.fps"}}});
  expectRefused(d, "parameters[0].values[1]", "fake.lanes");
}

TEST(Calibrate, FailedRunsAreReported) {
  Fixture f("fail", {{"parameters", {"fake.lanes"}}, {"targets", {"room.fps"}}});
  f.options.runner.command.push_back("--set");
  f.options.runner.command.push_back("fake.fail=1");
  EXPECT_EQ(f.run(), 1);
  EXPECT_NE(f.err.str().find("runs failed"), std::string::npos) << f.err.str();
  const auto j = f.result();
  EXPECT_GE(j["runs_failed"].get<int>(), 1);
  EXPECT_FALSE(j["failures"].empty());
  EXPECT_TRUE(j["objective"].is_null());
}

TEST(Validate, MarksFittedAndPredictedAndComputesRatios) {
  Fixture f("fit", {{"parameters", {"fake.lanes"}}, {"targets", {"room.fps"}}});
  ASSERT_EQ(f.run(), 0) << f.err.str();
  ValidateCommandOptions v;
  v.out = f.dir / "validation";
  v.figures = f.figures_file.string();
  v.calibration = (f.options.out / "calibration.json").string();
  v.scenes = {"room", "city"};
  v.runner.command = f.options.runner.command;
  v.runner.configs = {writeJson(f.dir / "layer.json", {{"fake.lanes", 3}}).string()};
  v.runner.tum_path = "/data/fr1";
  std::ostringstream out, err;
  ASSERT_EQ(runValidateCommand(v, out, err), 0) << err.str();
  const auto j = readJson(v.out / "validation.json");
  ASSERT_EQ(j["rows"].size(), 4u);
  std::map<std::string, nlohmann::json> rows;
  for (const auto& r : j["rows"])
    rows[r["figure"]] = r;
  EXPECT_EQ(rows["room.fps"]["status"], "fitted");
  EXPECT_EQ(rows["room.batch_cps"]["status"], "predicted");
  EXPECT_EQ(rows["city.fps"]["status"], "predicted");
  EXPECT_EQ(rows["room.construction_mw"]["status"], "fitted (energy factor)");
  // The --config layer reached every run (fake.lanes 3, fake model: fps 100 * lanes * s).
  EXPECT_NEAR(rows["room.fps"]["model"].get<double>(), 300, 1e-9);
  EXPECT_NEAR(rows["room.fps"]["error_percent"].get<double>(), -25, 1e-9);
  EXPECT_NEAR(rows["city.fps"]["model"].get<double>(), 150, 1e-9);
  EXPECT_NEAR(rows["room.batch_cps"]["model"].get<double>(), 5, 1e-9);
  EXPECT_EQ(rows["room.batch_cps"]["error_percent"].get<double>(), 0);
  // The TUM column: Room's figures on the real sequence (scene factor 0.9 in the fake).
  EXPECT_NEAR(rows["room.fps"]["tum"].get<double>(), 270, 1e-9);
  EXPECT_FALSE(rows["city.fps"].contains("tum"));
  std::ifstream md(v.out / "validation.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("| fitted |"), std::string::npos);
  EXPECT_NE(ss.str().find("| predicted |"), std::string::npos);
  EXPECT_NE(ss.str().find("TUM fr1"), std::string::npos);
}

TEST(Validate, FailedRunsShowInTheTable) {
  const fs::path dir = scratch("v");
  ValidateCommandOptions v;
  v.out = dir / "validation";
  v.figures = writeJson(dir / "figures.json", figures(400)).string();
  v.scenes = {"room"};
  v.runner.command = {GLEANMER_FAKE_MODEL, "--scenario", "{scenario}", "--out", "{out}", "--set",
                      "fake.fail=1"};
  std::ostringstream out, err;
  EXPECT_EQ(runValidateCommand(v, out, err), 1);
  const auto j = readJson(v.out / "validation.json");
  EXPECT_EQ(j["rows"].size(), 3u);
  EXPECT_TRUE(j["rows"][0]["model"].is_null());
  EXPECT_NE(out.str().find("failed"), std::string::npos);
}

TEST(PaperFigures, ShippedFileLoadsWithEveryScene) {
  const PaperFigures f = PaperFigures::load(GLEANMER_PAPER_FIGURES);
  for (const char* id : {"room.fps", "room.cps", "room.cache_fps", "room.batch_cps",
                         "room.area_fig7c", "city.fps", "forest.map_kb"}) {
    EXPECT_NE(f.find(id), nullptr) << id;
  }
  EXPECT_TRUE(f.find("room.batch_cps")->ratio);
  EXPECT_EQ(f.find("room.fps")->paper_min, 331);
  EXPECT_EQ(f.find("room.cache_cps")->paper_max, 9);
}

TEST(PaperFigures, BadFileNamesTheKey) {
  const fs::path dir = scratch("bad");
  auto j = figures(400);
  j["figures"][2].erase("over");
  const auto file = writeJson(dir / "f.json", j);
  try {
    PaperFigures::load(file);
    FAIL() << "accepted a ratio without over";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() +
                                         ": figures.room.batch_cps.over: missing (a "
                                         "ratio needs it)");
  }
}

TEST(Objective, LogErrorIsZeroInsideARange) {
  EXPECT_EQ(logError(5, 4, 10), 0);
  EXPECT_NEAR(logError(2, 4, 10), std::log(0.5), 1e-12);
  EXPECT_NEAR(logError(20, 4, 10), std::log(2.0), 1e-12);
  EXPECT_NEAR(percentError(2, 4, 10), -50, 1e-12);
}

}  // namespace
}  // namespace gleanmer::calibration
