// The sensitivity command against a fake runner whose figures are known functions of its --set
// values (fake_runner.cpp): the moves of integer and float keys, clamping, impossible moves, the
// percentages and their order, failed points, byte-identical outputs and the tornado charts.
#include "gleanmer/sensitivity/sensitivity.h"

#include <gtest/gtest.h>

#include <optional>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "gleanmer/apps/sensitivity_command.h"
#include "gleanmer/report/svg.h"

namespace {

// Hand-written matching instead of std::regex: GCC 12's <regex> trips -Wmaybe-uninitialized in
// the sanitizer build.
// The text between `open` and the next `close` after position p, or nullopt; p moves past it.
std::optional<std::string> between(const std::string& text, const std::string& open,
                                   const std::string& close, std::size_t& p) {
  const std::size_t a = text.find(open, p);
  if (a == std::string::npos) return std::nullopt;
  const std::size_t b = text.find(close, a + open.size());
  if (b == std::string::npos) return std::nullopt;
  p = b + close.size();
  return text.substr(a + open.size(), b - a - open.size());
}

// The value of attribute `name` in the tag starting at `tag` (e.g. x="1.5" -> "1.5").
std::string attribute(const std::string& tag, const std::string& name) {
  std::size_t p = 0;
  return between(tag, " " + name + "=\"", "\"", p).value_or("");
}


using namespace gleanmer::sensitivity;
using gleanmer::config::boolParam;
using gleanmer::config::floatParam;
using gleanmer::config::intParam;
using gleanmer::config::ParamRegistry;
using gleanmer::config::ParamSpec;
using gleanmer::config::pow2Param;

std::filesystem::path scratchDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gleanmer_sensitivity_" + std::string(info->name()) + "_" + name + "_" +
                    std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ParamSpec withPlausible(ParamSpec s, double lo, double hi) {
  s.plausible_min = lo;
  s.plausible_max = hi;
  s.plausible_reason = "test";
  return s;
}

// The keys the fake runner knows: t.a (fps, area), t.b (cps, query mW), t.c (construction mW,
// its +100 % clamped at 15), t.e (no effect, at its valid minimum), t.f (its +100 % point fails).
ParamRegistry testRegistry(bool plausible_a = true) {
  ParamRegistry r;
  ParamSpec a = intParam("t.a", 4, "units", 1, 100, "a");
  r.add(plausible_a ? withPlausible(a, 2, 16) : a);
  r.add(floatParam("t.b", 1.0, "", 0.1, 10, "b"));
  r.add(intParam("t.c", 10, "", 1, 15, "c"));
  r.add(intParam("t.e", 1, "", 1, 100, "e"));
  r.add(intParam("t.f", 10, "", 1, 100, "f"));
  r.add(boolParam("t.flag", false, "flag"));
  return r;
}

Move move(const ParamSpec& s, double base, Direction d) { return planMove(s, base, d); }

TEST(SensitivityMove, IntegerKeysHalveAndDoubleRounded) {
  const ParamSpec s = intParam("k", 4, "", 0, 100, "");
  EXPECT_EQ(move(s, 4, Direction::kDown).text, "2");
  EXPECT_EQ(move(s, 4, Direction::kUp).text, "8");
  EXPECT_EQ(move(s, 3, Direction::kDown).text, "2");  // 1.5 rounded
  EXPECT_EQ(move(s, 3, Direction::kUp).text, "6");
  EXPECT_EQ(move(s, 7, Direction::kDown).text, "4");  // 3.5 rounded
}

TEST(SensitivityMove, IntegerMovesAreAtLeastOneAway) {
  const ParamSpec s = intParam("k", 1, "", -10, 100, "");
  EXPECT_EQ(move(s, 1, Direction::kDown).text, "0");  // 0.5 rounds back to 1
  EXPECT_EQ(move(s, 1, Direction::kUp).text, "2");
  EXPECT_EQ(move(s, 0, Direction::kDown).text, "-1");
  EXPECT_EQ(move(s, 0, Direction::kUp).text, "1");
  EXPECT_TRUE(move(s, 1, Direction::kDown).possible);
  EXPECT_FALSE(move(s, 1, Direction::kDown).clamped);
}

TEST(SensitivityMove, FloatKeysHalveAndDoubleExactly) {
  const ParamSpec s = floatParam("k", 0.3, "", 0, 10, "");
  const Move down = move(s, 0.3, Direction::kDown), up = move(s, 0.3, Direction::kUp);
  EXPECT_EQ(down.text, "0.15");
  EXPECT_EQ(up.text, "0.6");
  EXPECT_DOUBLE_EQ(down.value, 0.15);
  EXPECT_DOUBLE_EQ(up.value, 0.6);
  EXPECT_FALSE(move(s, 0, Direction::kUp).possible);  // a relative move of 0 is no move
  EXPECT_NE(move(s, 0, Direction::kUp).note.find("default is 0"), std::string::npos);
}

TEST(SensitivityMove, ClampedAtTheValidRange) {
  const ParamSpec s = intParam("k", 10, "", 1, 15, "");
  const Move up = move(s, 10, Direction::kUp);
  EXPECT_TRUE(up.possible);
  EXPECT_TRUE(up.clamped);
  EXPECT_EQ(up.text, "15");
  EXPECT_DOUBLE_EQ(up.requested, 20);
  EXPECT_EQ(up.note, "clamped to the valid maximum 15");
  const ParamSpec f = floatParam("k", 0.3, "", 0.2, 10, "");
  const Move down = move(f, 0.3, Direction::kDown);
  EXPECT_TRUE(down.clamped);
  EXPECT_EQ(down.text, "0.2");
  EXPECT_EQ(down.note, "clamped to the valid minimum 0.2");
}

TEST(SensitivityMove, ImpossibleAtABoundOrWithoutAPowerOfTwo) {
  const Move at_min = move(intParam("k", 1, "", 1, 100, ""), 1, Direction::kDown);
  EXPECT_FALSE(at_min.possible);
  EXPECT_EQ(at_min.note, "the default is the valid minimum 1");
  const Move at_max = move(floatParam("k", 10, "", 0.1, 10, ""), 10, Direction::kUp);
  EXPECT_FALSE(at_max.possible);
  EXPECT_EQ(at_max.note, "the default is the valid maximum 10");
  const ParamSpec p = pow2Param("k", 1, "", 0, 64, "");
  EXPECT_FALSE(move(p, 1, Direction::kDown).possible);
  EXPECT_EQ(move(p, 1, Direction::kUp).text, "2");
  EXPECT_EQ(move(p, 8, Direction::kDown).text, "4");
}

TEST(SensitivityMove, OnlyNumericKeys) {
  EXPECT_THROW(move(boolParam("k", false, ""), 0, Direction::kUp), SensitivityError);
}

TEST(SensitivityPlan, SharedDefaultPointAndOnePointPerPossibleMove) {
  const ParamRegistry reg = testRegistry();
  const SensitivityPlan plan = makePlan(reg, {"t.a", "t.e"}, {}, "room", 3);
  ASSERT_EQ(plan.points.size(), 4u);  // default, t.a down, t.a up, t.e up (t.e down impossible)
  EXPECT_EQ(plan.points[0].name, "default");
  EXPECT_TRUE(plan.points[0].settings.empty());
  EXPECT_EQ(plan.points[1].name, "t.a-2");
  EXPECT_EQ(plan.points[2].name, "t.a-8");
  EXPECT_EQ(plan.points[3].name, "t.e-2");
  EXPECT_EQ(plan.pointOf(1, Direction::kDown), 0u);
}

TEST(SensitivityPlan, SetGivesEveryPointAndTheDefaultValue) {
  const ParamRegistry reg = testRegistry();
  const SensitivityPlan plan = makePlan(reg, {"t.a"}, {"t.a=6", "t.b=2"}, "room", -1);
  EXPECT_EQ(plan.parameters[0].base_text, "6");
  EXPECT_EQ(plan.parameters[0].down.text, "3");
  EXPECT_EQ(plan.parameters[0].up.text, "12");
  ASSERT_EQ(plan.points.size(), 3u);
  EXPECT_EQ(plan.points[0].settings.size(), 2u);
  const auto& up = plan.points[2].settings;
  ASSERT_EQ(up.size(), 2u);
  EXPECT_EQ(up[0].key, "t.a");
  EXPECT_EQ(up[0].value, "12");
  EXPECT_EQ(up[1].key, "t.b");
}

TEST(SensitivityPlan, WithoutKeysEveryParameterWithAPlausibleRange) {
  const ParamRegistry reg = testRegistry();
  const SensitivityPlan plan = makePlan(reg, {}, {}, "room", -1);
  ASSERT_EQ(plan.parameters.size(), 1u);
  EXPECT_EQ(plan.parameters[0].key, "t.a");
  const ParamRegistry none = testRegistry(false);
  EXPECT_THROW(makePlan(none, {}, {}, "room", -1), SensitivityError);
}

TEST(SensitivityPlan, BadKeysAndValues) {
  const ParamRegistry reg = testRegistry();
  EXPECT_THROW(makePlan(reg, {"t.nope"}, {}, "room", -1), SensitivityError);
  EXPECT_THROW(makePlan(reg, {"t.flag"}, {}, "room", -1), SensitivityError);
  EXPECT_THROW(makePlan(reg, {"t.a", "t.a"}, {}, "room", -1), SensitivityError);
  EXPECT_THROW(makePlan(reg, {"t.a"}, {"t.a=1000"}, "room", -1), SensitivityError);
  EXPECT_THROW(makePlan(reg, {"t.a"}, {"t.a"}, "room", -1), SensitivityError);
}

struct CommandRun {
  int code = -1;
  std::string out, err;
};

CommandRun runCommand(const ParamRegistry& reg, const std::filesystem::path& dir,
                      std::vector<std::string> keys) {
  gleanmer::apps::SensitivityCommandOptions o;
  o.out = dir;
  o.keys = std::move(keys);
  o.jobs = 2;
  o.runner = std::string(GLEANMER_FAKE_RUNNER) + " --scenario {scenario} --out {out}";
  std::ostringstream out, err;
  CommandRun r;
  r.code = gleanmer::apps::runSensitivityCommand(o, reg, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

const std::vector<std::string> kAllKeys = {"t.f", "t.e", "t.c", "t.b", "t.a"};

class SensitivityRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratchDir("run");
    run_ = runCommand(reg_, dir_, kAllKeys);
    json_ = nlohmann::json::parse(readFile(dir_ / "sensitivity.json"));
  }
  const nlohmann::json& param(const std::string& key) const {
    for (const auto& p : json_["parameters"])
      if (p["key"] == key) return p;
    throw std::runtime_error("no parameter " + key);
  }
  double change(const std::string& key, const char* dir, const char* figure) const {
    return param(key)[dir]["change_percent"][figure].get<double>();
  }
  std::string section(const std::string& md, const std::string& heading) const {
    const auto start = md.find("## " + heading + "\n");
    EXPECT_NE(start, std::string::npos) << heading;
    const auto end = md.find("\n## ", start + 3);
    return md.substr(start, end == std::string::npos ? std::string::npos : end - start);
  }

  ParamRegistry reg_ = testRegistry();
  std::filesystem::path dir_;
  CommandRun run_;
  nlohmann::json json_;
};

TEST_F(SensitivityRun, PercentagesAgainstTheDefaultPoint) {
  EXPECT_EQ(run_.code, 1) << run_.err;  // t.f's +100 % point fails
  EXPECT_DOUBLE_EQ(json_["default"]["values"]["fps"].get<double>(), 100);
  EXPECT_NEAR(change("t.a", "down", "fps"), -50, 1e-9);
  EXPECT_NEAR(change("t.a", "up", "fps"), 100, 1e-9);
  EXPECT_NEAR(change("t.a", "down", "accelerator_mm2"), -0.2 / 1.4 * 100, 1e-9);
  EXPECT_NEAR(change("t.a", "up", "accelerator_mm2"), 0.4 / 1.4 * 100, 1e-9);
  EXPECT_NEAR(change("t.b", "down", "cps"), -5, 1e-9);
  EXPECT_NEAR(change("t.b", "up", "cps"), 10, 1e-9);
  EXPECT_NEAR(change("t.b", "up", "query_mw"), 100, 1e-9);
  EXPECT_NEAR(change("t.c", "down", "construction_mw"), -25, 1e-9);
  EXPECT_NEAR(change("t.c", "up", "construction_mw"), 25, 1e-9);  // clamped to 15, not 20
  EXPECT_NEAR(change("t.a", "up", "cps"), 0, 1e-12);
  EXPECT_TRUE(param("t.c")["up"]["clamped"].get<bool>());
  EXPECT_DOUBLE_EQ(param("t.c")["up"]["value"].get<double>(), 15);
  EXPECT_EQ(param("t.b")["down"]["point"], "t.b-0.5");
}

TEST_F(SensitivityRun, SortedByTheLargestEffectPerFigure) {
  const std::vector<std::string> fps = {"t.a", "t.b", "t.c", "t.e", "t.f"};
  const std::vector<std::string> cmw = {"t.c", "t.a", "t.b", "t.e", "t.f"};
  const std::vector<std::string> qmw = {"t.b", "t.a", "t.c", "t.e", "t.f"};
  EXPECT_EQ(json_["ranking"]["fps"].get<std::vector<std::string>>(), fps);
  EXPECT_EQ(json_["ranking"]["construction_mw"].get<std::vector<std::string>>(), cmw);
  EXPECT_EQ(json_["ranking"]["query_mw"].get<std::vector<std::string>>(), qmw);
  // The Markdown tables in the same order.
  const std::string md = readFile(dir_ / "sensitivity.md");
  const std::string table = section(md, "construction power (mW)");
  std::vector<std::string> rows;
  for (std::size_t p = 0; const auto key = between(table, "\n| `", "` |", p);)
    rows.push_back(*key);
  EXPECT_EQ(rows, cmw);
  EXPECT_NE(table.find("| `t.c` | 5 | 15 | -25.00 % | 15 | 25 | +25.00 % |"), std::string::npos)
      << table;
}

TEST_F(SensitivityRun, FailedAndImpossiblePointsAreShown) {
  EXPECT_NE(run_.err.find("1 of 10 points failed"), std::string::npos) << run_.err;
  EXPECT_EQ(json_["failed_points"], 1);
  EXPECT_FALSE(param("t.f")["up"]["ok"].get<bool>());
  EXPECT_EQ(param("t.f")["up"]["status"], "failed: exit code 3, no report.json");
  EXPECT_TRUE(param("t.f")["up"]["change_percent"]["fps"].is_null());
  EXPECT_TRUE(param("t.f")["down"]["ok"].get<bool>());
  EXPECT_FALSE(param("t.e")["down"]["possible"].get<bool>());
  const std::string md = readFile(dir_ / "sensitivity.md");
  const std::string fps = section(md, "construction throughput (fps)");
  EXPECT_NE(fps.find("| `t.f` | 5 | 100 | +0.00 % | 20 | failed: exit code 3, no report.json | |"),
            std::string::npos)
      << fps;
  EXPECT_NE(fps.find("| `t.e` | impossible: the default is the valid minimum 1 | | | 2 |"),
            std::string::npos)
      << fps;
  EXPECT_NE(md.find("| `t.c` | 10 | 5 | 15 (clamped to the valid maximum 15) |"),
            std::string::npos)
      << md;
}

TEST_F(SensitivityRun, SameInputsSameBytes) {
  const auto other = scratchDir("again");
  const CommandRun again = runCommand(reg_, other, kAllKeys);
  EXPECT_EQ(again.code, run_.code);
  std::vector<std::string> files = {"sensitivity.md", "sensitivity.json"};
  for (const char* f : {"fps", "cps", "construction_mw", "query_mw", "accelerator_mm2"})
    files.push_back(std::string("tornado_") + f + ".svg");
  for (const std::string& f : files) {
    const std::string a = readFile(dir_ / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, readFile(other / f)) << f;
  }
}

TEST_F(SensitivityRun, TornadoHasOneBarPairPerKeyInSortedOrder) {
  const std::string svg = readFile(dir_ / "tornado_query_mw.svg");
  std::vector<std::string> labels;
  for (std::size_t p = 0;
       const auto key = between(svg, "<g class=\"tornado-row\" data-label=\"", "\">", p);) {
    labels.push_back(*key);
    const std::string body = between(svg, "", "</g>", p).value_or("");
    std::size_t bars = 0;
    for (std::size_t q = body.find("<rect"); q != std::string::npos; q = body.find("<rect", q + 1))
      ++bars;
    // t.e's -50 % is impossible and t.f's +100 % failed: one bar and a note each.
    EXPECT_EQ(bars, *key == "t.e" || *key == "t.f" ? 1u : 2u) << *key;
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"t.b", "t.a", "t.c", "t.e", "t.f"}));
  EXPECT_NE(svg.find("+100 %: failed"), std::string::npos);
  EXPECT_NE(svg.find("-50 %: impossible"), std::string::npos);
}

TEST(SensitivityCommand, BadInputIsOneLineAndExit120) {
  const ParamRegistry reg = testRegistry();
  for (const auto& keys : std::vector<std::vector<std::string>>{{"t.nope"}, {"t.flag"}}) {
    const auto dir = scratchDir("bad");
    const CommandRun r = runCommand(reg, dir, keys);
    EXPECT_EQ(r.code, 120);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("sensitivity: ", 0), 0u) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "default")) << "no point ran";
  }
}

TEST(TornadoChart, BarsLeftAndRightOfZero) {
  gleanmer::report::TornadoChart c;
  c.rows = {{"k", -50, 100, "", ""}};
  const std::string svg = gleanmer::report::tornadoChartSvg(c);
  // The zero line is in the middle of the plot (x 475); -50 ends left of it, +100 right.
  // The bars are the rects that carry a <title> (the frame and the grid have none).
  std::vector<std::pair<double, double>> bars;
  for (std::size_t p = 0; const auto tag = between(svg, "<rect", ">", p);) {
    if (svg.compare(p, 7, "<title>") != 0) continue;
    bars.emplace_back(std::stod(attribute(*tag, "x")), std::stod(attribute(*tag, "width")));
  }
  ASSERT_EQ(bars.size(), 2u);
  EXPECT_NEAR(bars[0].first + bars[0].second, 475, 0.01);  // ends at 0
  EXPECT_NEAR(bars[1].first, 475, 0.01);                    // starts at 0
  EXPECT_NEAR(bars[1].second, 2 * bars[0].second, 0.02);
}

}  // namespace
