// Sweep plan (cross-product order, names, bad --set syntax), sweep files, the process runner with
// the fake runner (4 points in parallel), comparisons, and the CLI11 hooks.
#include "gleanmer/sweep/sweep.h"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <sstream>

#include "gleanmer/apps/sweep_commands.h"
#include "gleanmer/power/energy_table.h"
#include "gleanmer/power/table_error.h"
#include "gleanmer/sweep/comparison.h"
#include "svg_text_boxes.h"
#include "test_util.h"

namespace gleanmer::power {
namespace {

using namespace gleanmer::sweep;
using namespace gleanmer::apps;

const std::string kFake = GLEANMER_FAKE_RUNNER;
const std::filesystem::path kSweeps = GLEANMER_POWER_SWEEPS_DIR;

TEST(SweepPlan, CrossProductOrderFirstAxisSlowest) {
  SweepPlan p;
  p.addSetOption("accel.cache.size_kb=0,22,44");
  p.addSetOption("accel.regression.batch=1,16");
  ASSERT_EQ(p.size(), 6u);
  const auto pts = p.points();
  const std::vector<std::pair<std::string, std::string>> want = {
      {"0", "1"}, {"0", "16"}, {"22", "1"}, {"22", "16"}, {"44", "1"}, {"44", "16"}};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(pts[i].index, i);
    ASSERT_EQ(pts[i].settings.size(), 2u);
    EXPECT_EQ(pts[i].settings[0].key, "accel.cache.size_kb");
    EXPECT_EQ(pts[i].settings[0].value, want[i].first);
    EXPECT_EQ(pts[i].settings[1].value, want[i].second);
  }
  EXPECT_EQ(pts[3].name, "accel.cache.size_kb-22__accel.regression.batch-16");
}

TEST(SweepPlan, NamesAreSanitisedAndUnique) {
  EXPECT_EQ(SweepPlan::pointName({{"a.b", "x/y z"}}), "a.b-x_y_z");
  EXPECT_EQ(SweepPlan::pointName({}), "default");
  SweepPlan p;
  p.addSetOption("k=a/b,a_b");
  EXPECT_THROW(p.points(), SweepError);
}

TEST(SweepPlan, BadSetSyntaxIsAnError) {
  for (const char* bad : {"nokey", "=1,2", "k=", "k=1,,2", "k=1,1", "bad key=1", "k=1,"}) {
    try {
      parseSetOption(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const SweepError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  SweepPlan p;
  p.addSetOption("k=1");
  EXPECT_THROW(p.addSetOption("k=2"), SweepError);  // the same key twice
  const SweepAxis a = parseSetOption(" accel.number_format = float32 , float19 ");
  EXPECT_EQ(a.key, "accel.number_format");
  EXPECT_EQ(a.values, (std::vector<std::string>{"float32", "float19"}));
}

TEST(SweepPlan, LinkedAxesMoveTogether) {
  SweepPlan p;
  p.addSetOption("accel.regression.batch=1,16");
  p.addLinkedAxes({parseSetOption("accel.cache.size_kb=8,16,44", true),
                   parseSetOption("accel.cache.ways=2,4,11", true)});
  ASSERT_EQ(p.size(), 6u);  // 2 x 3, not 2 x 3 x 3
  const auto pts = p.points();
  EXPECT_EQ(pts[1].name, "accel.regression.batch-1__accel.cache.size_kb-16__accel.cache.ways-4");
  EXPECT_EQ(pts[5].settings[2].value, "11");
  EXPECT_EQ(pts[5].settings[1].value, "44");
  // A linked axis may repeat a value; it must have its dimension's length.
  EXPECT_NO_THROW(parseSetOption("k=1,1", true));
  SweepPlan q;
  q.addSetOption("a=1,2");
  SweepAxis three = parseSetOption("b=1,2,3", true);
  three.linked = true;
  EXPECT_THROW(q.addAxis(three), SweepError);
}

TEST(SweepPlan, ASetOverAFilesAxisReplacesItsValues) {
  SweepFile f = SweepFile::load(kSweeps / "batch.json");
  const std::string key = f.plan.axes().front().key;
  EXPECT_TRUE(f.plan.setAxis(parseSetOption(key + "=1,4,16")));
  ASSERT_EQ(f.plan.axes().size(), 1u);
  EXPECT_EQ(f.plan.axes().front().values, (std::vector<std::string>{"1", "4", "16"}));
  EXPECT_FALSE(f.plan.setAxis(parseSetOption("other.key=1,2")));  // a new axis
  EXPECT_EQ(f.plan.size(), 6u);
}

TEST(SelectorsAndRanges, PaperRatioRangesAreCheckedPerPoint) {
  const std::vector<RatioRange> r =
      parseRatioRanges(nlohmann::json::parse(R"({"ratio_range": {"fps": [4, 7]}})"));
  ASSERT_EQ(r.size(), 1u);
  Comparison c;
  c.names = {"none", "44", "big"};
  c.settings = {{}, {}, {}};
  c.errors = {"", "", ""};
  c.metrics = selectMetrics({"fps"});
  c.values = {{100.0, 138.0, 500.0}};
  c.paper_ranges = r;
  const std::string md = comparisonMarkdown(c);
  EXPECT_NE(md.find("| fps 4-7x | 1.38x **outside** | 5x inside |"), std::string::npos) << md;
  const auto j = comparisonJson(c);
  EXPECT_EQ(j["paper_ranges"][0]["runs"][0]["inside"], false);
  EXPECT_EQ(j["paper_ranges"][0]["runs"][1]["inside"], true);
  EXPECT_THROW(parseRatioRanges(nlohmann::json::parse(R"({"ratio_range": {"nosuch": [1, 2]}})")),
               SweepError);
  EXPECT_THROW(parseRatioRanges(nlohmann::json::parse(R"({"ratio_range": {"fps": [7, 4]}})")),
               SweepError);
}

TEST(SelectorsAndRanges, ComparedRunsShowTheSettingsThatDiffer) {
  const auto a = nlohmann::json::parse(
      R"({"config": {"accel": {"cache": {"size_kb": 44, "ways": 11}, "batch": 16}, "x": "s"}})");
  const auto b = nlohmann::json::parse(
      R"({"config": {"accel": {"cache": {"size_kb": 8, "ways": 11}, "batch": 16}}})");
  const auto s = differingSettings({a, b, std::nullopt});
  ASSERT_EQ(s.size(), 3u);
  ASSERT_EQ(s[0].size(), 2u);  // size_kb and x differ; ways and batch do not
  EXPECT_EQ(s[0][0], (Setting{"accel.cache.size_kb", "44"}));
  EXPECT_EQ(s[1][0], (Setting{"accel.cache.size_kb", "8"}));
  EXPECT_EQ(s[0][1], (Setting{"x", "s"}));
  EXPECT_EQ(s[1][1], (Setting{"x", "(absent)"}));
  EXPECT_EQ(s[2][0], (Setting{"accel.cache.size_kb", "(absent)"}));
}

TEST(SweepPlan, SelectorsFindOnePoint) {
  SweepPlan p;
  p.addSetOption("a=1,2");
  p.addSetOption("b=x,y");
  const auto pts = p.points();
  EXPECT_EQ(findPoint(pts, parseSelector("a=2,b=x")), 2u);
  EXPECT_THROW(findPoint(pts, parseSelector("a=2")), SweepError);  // two points
  EXPECT_THROW(findPoint(pts, parseSelector("a=3")), SweepError);  // none
  EXPECT_THROW(parseSelector("a"), SweepError);
}

TEST(SweepFiles, ShippedFilesLoadAndName) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(kSweeps)) {
    if (e.path().extension() != ".json") continue;
    const SweepFile f = SweepFile::load(e.path());
    ++n;
    EXPECT_FALSE(f.description.empty()) << e.path();
    EXPECT_FALSE(f.requires_keys.empty()) << e.path();
    EXPECT_FALSE(f.paper.empty()) << e.path();
    const auto pts = f.plan.points();
    EXPECT_GE(pts.size(), 2u);
    if (!f.baseline.empty()) {
      EXPECT_NO_THROW(findPoint(pts, f.baseline)) << e.path();
    }
    EXPECT_NO_THROW(selectMetrics(f.metrics)) << e.path();
    for (const auto& [key, who] : f.requires_keys.items()) {
      const bool swept = std::any_of(f.plan.axes().begin(), f.plan.axes().end(),
                                     [&](const SweepAxis& a) { return a.key == key; });
      EXPECT_TRUE(swept) << e.path() << " " << key;
    }
  }
  EXPECT_EQ(n, 6);
}

TEST(SweepFiles, MalformedFileNamesFileAndKey) {
  const auto dir = testing::scratchDir("file");
  testing::writeText(dir / "s.json", R"({"format": "gleanmer-sweep/1", "name": "x",
    "description": "d", "set": [{"key": "k", "values": ["1", "1"]}]})");
  try {
    SweepFile::load(dir / "s.json");
    FAIL();
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: set[0]"), std::string::npos) << e.what();
  }
}

RunnerOptions fakeOptions(const std::filesystem::path& out, unsigned jobs,
                          const std::filesystem::path& barrier = {}, int count = 0) {
  RunnerOptions o;
  o.command = {kFake, "--scenario", "{scenario}", "--out", "{out}"};
  if (!barrier.empty()) {
    o.command.push_back("--barrier");
    o.command.push_back(barrier.string());
    o.command.push_back(std::to_string(count));
  }
  o.out_dir = out;
  o.scenario = "room";
  o.jobs = jobs;
  return o;
}

TEST(SweepRunner, PointCommandSubstitutesAndAppendsSets) {
  SweepPlan p;
  p.addSetOption("a=1");
  const auto pt = p.points().front();
  RunnerOptions o = fakeOptions("/tmp/out", 1);
  EXPECT_EQ(pointCommand(o, pt), (std::vector<std::string>{kFake, "--scenario", "room", "--out",
                                                           "/tmp/out/a-1", "--set", "a=1"}));
  o.command = {"x", "{sets}", "--name", "{name}"};
  EXPECT_EQ(pointCommand(o, pt), (std::vector<std::string>{"x", "--set", "a=1", "--name", "a-1"}));
}

TEST(SweepRunner, FourPointsRunInParallelAndCompare) {
  const auto dir = testing::scratchDir("par");
  SweepPlan p;
  p.addSetOption("accel.cache.size_kb=0,44");
  p.addSetOption("accel.regression.batch=1,16");
  const auto pts = p.points();
  // Every fake runner waits until all four are up: the sweep only completes if the four
  // processes run at the same time.
  std::vector<std::string> finished;
  const auto results = runSweep(pts, fakeOptions(dir / "out", 4, dir / "barrier", 4),
                                [&](const PointResult& r) { finished.push_back(r.point.name); });
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(finished.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(results[i].ok()) << results[i].error;
    EXPECT_EQ(results[i].point.name, pts[i].name);  // plan order
    EXPECT_EQ(results[i].exit_code, 0);
    ASSERT_TRUE(results[i].report);
    EXPECT_EQ((*results[i].report)["scenario"], "room");
    EXPECT_TRUE(std::filesystem::exists(results[i].dir / "report.md"));
    EXPECT_NE(testing::readText(results[i].dir / "run.log").find("fake_runner"), std::string::npos);
  }
  // Baseline: cache 0, batch 1. fps doubles with the 44 KB cache, cps x4 with batch 16.
  const Comparison c = compareSweep(
      "t", results, findPoint(pts, parseSelector("accel.cache.size_kb=0,accel.regression.batch=1")),
      selectMetrics({"fps", "cps", "construction_mw"}));
  EXPECT_EQ(c.baseline, 0u);
  EXPECT_NEAR(*c.ratio(0, 2), 2.0, 1e-9);  // cache 44, batch 1
  EXPECT_NEAR(*c.ratio(0, 1), 1.0, 1e-9);
  EXPECT_NEAR(*c.ratio(1, 1), 4.0, 1e-9);  // batch 16
  EXPECT_NEAR(*c.ratio(1, 3), 4.0, 1e-9);
  EXPECT_NEAR(*c.ratio(2, 3), 1.0, 1e-9);
  const auto files = writeComparison(c, dir / "out");
  EXPECT_EQ(files.size(), 5u);  // md, json, svg, pareto.svg, html
  // The plots name the runs by their settings, the keys shortened to what tells them apart.
  const std::string svg = testing::readText(dir / "out" / "comparison.svg");
  EXPECT_NE(svg.find(">size_kb=44, batch=16</text>"), std::string::npos) << svg;
  const std::string pareto = testing::readText(dir / "out" / "pareto.svg");
  EXPECT_NE(pareto.find("size_kb=0, batch=1</text>"), std::string::npos) << pareto;
  EXPECT_NE(pareto.find("construction throughput (fps)"), std::string::npos);
  Comparison fixed = c;  // a setting with one value everywhere names no column
  for (auto& settings : fixed.settings)
    settings.push_back({"accel.cache.ways", "11"});
  EXPECT_EQ(columnLabels(fixed)[3], "size_kb=44, batch=16");
  fixed.settings.assign(fixed.settings.size(), {});
  EXPECT_EQ(columnLabels(fixed)[1], c.names[1]);
  gleanmer::report::svg_check::expectReadable(svg);
  gleanmer::report::svg_check::expectReadable(pareto);
  const std::string html = testing::readText(dir / "out" / "comparison.html");
  EXPECT_NE(html.find(svg), std::string::npos);
  EXPECT_NE(html.find(pareto), std::string::npos);
  EXPECT_NE(html.find("<td>construction throughput (fps)</td><td class=\"num\">100</td>"),
            std::string::npos)
      << html;
  const std::string md = testing::readText(dir / "out" / "comparison.md");
  EXPECT_NE(md.find("| construction throughput (fps) | 100 | 100 (1x) | 200 (2x) | 200 (2x) |"),
            std::string::npos)
      << md;
  const auto j = testing::readJson(dir / "out" / "comparison.json");
  EXPECT_EQ(j["metrics"][1]["ratios"][3], 4.0);
}

// Host wall time differs between any two runs of a point, so the default metric set leaves it
// out (a sweep's comparison is then the same bytes on every backend); by key it is still there.
TEST(Comparison, HostWallTimeOnlyWhenAskedFor) {
  const std::vector<Metric> def = selectMetrics({});
  EXPECT_EQ(def.size(), headlineMetrics().size() - 1);
  for (const Metric& m : def) {
    EXPECT_FALSE(m.host) << m.key;
    EXPECT_NE(m.key, "wall_seconds");
  }
  const std::vector<Metric> wall = selectMetrics({"fps", "wall_seconds"});
  ASSERT_EQ(wall.size(), 2u);
  EXPECT_EQ(wall[1].key, "wall_seconds");
  EXPECT_TRUE(wall[1].host);
}

TEST(SweepRunner, FailuresAreReportedPerPoint) {
  const auto dir = testing::scratchDir("fail");
  SweepPlan p;
  p.addSetOption("fake.fail=1");
  p.addAxis({"x", {"a"}});
  SweepPlan q;
  q.addSetOption("fake.noreport=1");
  auto r1 = runSweep(p.points(), fakeOptions(dir / "o1", 2));
  ASSERT_EQ(r1.size(), 1u);
  EXPECT_EQ(r1[0].exit_code, 3);
  EXPECT_FALSE(r1[0].ok());
  EXPECT_TRUE(r1[0].report);  // a report was written, but the run failed
  EXPECT_NE(r1[0].error.find("exit code 3"), std::string::npos);
  auto r2 = runSweep(q.points(), fakeOptions(dir / "o2", 2));
  EXPECT_NE(r2[0].error.find("no report.json"), std::string::npos);
  RunnerOptions bad = fakeOptions(dir / "o3", 1);
  bad.command[0] = "/no/such/runner";
  auto r3 = runSweep(q.points(), bad);
  EXPECT_FALSE(r3[0].ok());
}

void runCli(void (*add)(CLI::App&), const std::vector<std::string>& args, int& code) {
  CLI::App app{"test"};
  add(app);
  std::vector<const char*> argv = {"gleanmer-vp"};
  for (const std::string& a : args)
    argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
    code = -1;  // the callback must end parsing with Success or RuntimeError
  } catch (const CLI::ParseError& e) {
    code = app.exit(e);
  }
}

TEST(SweepCli, SweepCommandThroughCli11WithAFile) {
  const auto dir = testing::scratchDir("cli");
  int code = 0;
  runCli(addSweepCommand,
         {"sweep", "--file", (kSweeps / "cache.json").string(), "--scenario", "room", "--out",
          (dir / "out").string(), "--jobs", "2", "--quiet", "--runner",
          kFake + " --out {out} --scenario {scenario}"},
         code);
  EXPECT_EQ(code, 0);
  const auto j = testing::readJson(dir / "out" / "comparison.json");
  EXPECT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][j["baseline"].get<int>()]["settings"]["accel.cache.size_kb"], "0");
  const auto s = testing::readJson(dir / "out" / "sweep.json");
  EXPECT_EQ(s["points"][1]["argv"].back(), "accel.cache.size_kb=44");
  EXPECT_NE(testing::readText(dir / "out" / "comparison.md").find("Paper: the 44 KB cache"),
            std::string::npos);
}

TEST(SweepCli, BadInputAndFailedPointsGiveExitCodes) {
  const auto dir = testing::scratchDir("codes");
  std::ostringstream out, err;
  SweepCommandOptions o;
  o.sets = {"k"};
  EXPECT_EQ(runSweepCommand(o, out, err), kCommandBadInput);
  EXPECT_NE(err.str().find("bad --set 'k'"), std::string::npos) << err.str();
  o.sets = {"fake.fail=0,1"};
  o.runner = kFake + " --out {out}";
  o.out = dir / "out";
  o.quiet = true;
  EXPECT_EQ(runSweepCommand(o, out, err), kCommandPointFailed);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "comparison.md"));
  o.baseline = "7";
  EXPECT_EQ(runSweepCommand(o, out, err), kCommandBadInput);
  o.baseline = "";
  o.runner = kFake + " --out {out} --scenario {scenario}";  // needs a scenario
  EXPECT_EQ(runSweepCommand(o, out, err), kCommandBadInput);
  int code = 0;
  runCli(addSweepCommand, {"sweep", "--set", "=1"}, code);
  EXPECT_EQ(code, kCommandBadInput);
}

// Output folders are checked before any point runs: nothing is created, no point is started.
TEST(SweepCli, BadOutputFolderIsRefusedBeforeAnyPoint) {
  const auto dir = testing::scratchDir("out_folder");
  std::ofstream(dir / "plain") << "a file";
  std::ostringstream out, err;
  SweepCommandOptions o;
  o.sets = {"fake.fail=0,1"};
  o.runner = kFake + " --out {out}";
  o.quiet = true;
  o.out = dir / "plain" / "sweep";
  EXPECT_EQ(runSweepCommand(o, out, err), kCommandBadInput);
  EXPECT_NE(err.str().find("--out '" + o.out.string() + "': " + (dir / "plain").string() +
                           " is not a folder"),
            std::string::npos)
      << err.str();
  o.out = "";
  EXPECT_EQ(runSweepCommand(o, out, err), kCommandBadInput);
  EXPECT_NE(err.str().find("the path is empty"), std::string::npos) << err.str();
  CompareCommandOptions c;
  c.reports = {"a", "b"};
  c.out = (dir / "plain" / "cmp").string();
  EXPECT_EQ(runCompareCommand(c, out, err), kCommandBadInput);
  EXPECT_NE(err.str().find("compare: --out '" + c.out + "'"), std::string::npos) << err.str();
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
}

TEST(SweepCli, DryRunPrintsCommands) {
  std::ostringstream out, err;
  SweepCommandOptions o;
  o.sets = {"a=1,2"};
  o.scenario = "room";
  o.runner = "vp run --scenario {scenario} --out {out}";
  o.out = "sw";
  o.baseline = "a=2";
  o.dry_run = true;
  EXPECT_EQ(runSweepCommand(o, out, err), 0) << err.str();
  EXPECT_EQ(out.str(),
            "vp run --scenario room --out sw/a-1 --set a=1\n"
            "vp run --scenario room --out sw/a-2 --set a=2    # baseline\n");
}

// With this program's own run as the runner, every point's configuration is checked before any
// point runs (or is printed by --dry-run): one error lists the refused points.
TEST(SweepCli, RefusedPointsAreListedBeforeAnyPointRuns) {
  std::ostringstream out, err;
  SweepCommandOptions o;
  o.sets = {"accel.cache.size_kb=0,8,44,64"};
  o.scenario = "room";
  o.out = "sw";
  o.dry_run = true;
  std::vector<std::string> checked;
  o.check_point = [&](const std::vector<std::string>&, const std::vector<std::string>& sets) {
    checked.push_back(sets.at(0));
    return sets.at(0).ends_with("=8") || sets.at(0).ends_with("=64") ? std::string("no fit")
                                                                     : std::string();
  };
  EXPECT_EQ(runSweepCommand(o, out, err), kCommandBadInput);
  EXPECT_EQ(checked.size(), 4u);
  EXPECT_EQ(out.str(), "");  // nothing printed, nothing run
  EXPECT_NE(err.str().find("2 of 4 sweep points have a configuration the run refuses"),
            std::string::npos)
      << err.str();
  EXPECT_NE(err.str().find("point 1 (accel.cache.size_kb-8): no fit"), std::string::npos);
  EXPECT_NE(err.str().find("point 3 (accel.cache.size_kb-64): no fit"), std::string::npos);
  // A runner of one's own is not checked (the check is this program's run).
  o.runner = "vp run --scenario {scenario} --out {out}";
  checked.clear();
  EXPECT_EQ(runSweepCommand(o, out, err), 0);
  EXPECT_TRUE(checked.empty());
}

TEST(SweepCli, FramesReachEveryRun) {
  std::ostringstream out, err;
  SweepCommandOptions o;
  o.sets = {"a=1,2"};
  o.scenario = "room";
  o.runner = "vp run --scenario {scenario} --out {out}";
  o.out = "sw";
  o.frames = 60;
  o.dry_run = true;
  EXPECT_EQ(runSweepCommand(o, out, err), 0) << err.str();
  EXPECT_EQ(out.str(),
            "vp run --scenario room --out sw/a-1 --frames 60 --set a=1    # baseline\n"
            "vp run --scenario room --out sw/a-2 --frames 60 --set a=2\n");
}

TEST(CompareCli, TwoReportsSideBySide) {
  const auto dir = testing::scratchDir("cmp");
  SweepPlan p;
  p.addSetOption("accel.number_format=float32,float19");
  const auto results = runSweep(p.points(), fakeOptions(dir, 2));
  ASSERT_TRUE(results[0].ok() && results[1].ok());
  std::ostringstream out, err;
  CompareCommandOptions o;
  o.reports = {results[0].dir.string(), (results[1].dir / "report.json").string()};
  o.metrics = {"map_kb"};
  EXPECT_EQ(runCompareCommand(o, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("| map size in the buffer (KB) | 100 | 64 (0.64x) |"), std::string::npos)
      << out.str();
  int code = 0;
  runCli(addCompareCommand,
         {"compare", results[0].dir.string(), results[1].dir.string(), "--out",
          (dir / "cmp").string(), "--baseline", "1"},
         code);
  EXPECT_EQ(code, 0);
  EXPECT_EQ(testing::readJson(dir / "cmp" / "comparison.json")["baseline"], 1);
  o.reports = {results[0].dir.string()};
  EXPECT_EQ(runCompareCommand(o, out, err), kCommandBadInput);
  o.reports = {results[0].dir.string(), (dir / "nothing").string()};
  EXPECT_EQ(runCompareCommand(o, out, err), kCommandBadInput);
  o.reports = {results[0].dir.string(), results[1].dir.string()};
  o.metrics = {"nosuch"};
  EXPECT_EQ(runCompareCommand(o, out, err), kCommandBadInput);
  EXPECT_NE(err.str().find("unknown metric 'nosuch'"), std::string::npos);
}

}  // namespace
}  // namespace gleanmer::power
