// Report writers: golden Markdown and JSON for a fixed RunReport, JSON round trip, SVG plots.
// Set GLEANMER_UPDATE_GOLDEN=1 to rewrite the golden files after an intended change.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "chip_architecture.h"
#include "gleanmer/power/report_writer.h"
#include "gleanmer/report/progress_bar.h"
#include "gleanmer/report/svg.h"
#include "svg_text_boxes.h"
#include "test_util.h"

namespace gleanmer::power {
namespace {

using namespace gleanmer::report;

const std::filesystem::path kGolden = GLEANMER_POWER_GOLDEN_DIR;

// A fixed report with every section filled; numbers are arbitrary but exact in binary
// (multiples of 1/8 or integers) so the formatted output does not depend on rounding details.
RunReport fixedReport() {
  RunReport r;
  r.tool = "gleanmer-vp";
  r.tool_version = "0.1.0";
  r.scenario = "room";
  r.label = "accel.cache.size_kb-44";
  r.throughput.frames = 20;
  r.throughput.queries = 4000;
  r.throughput.sequence_frames = 1360;
  PhaseReport c;
  c.corner = "construction";
  c.vdd_v = 0.85;
  c.freq_hz = 125e6;
  c.cycles = 7500000;
  c.seconds = 0.06;
  c.energy_uj = 225;
  c.total_mw = 3.75;
  c.dynamic_mw = 3.25;
  c.clock_mw = 0.375;
  c.leakage_mw = 0.125;
  c.peripheral_idle_mw = 38;
  c.calibration_status = "calibrated";
  c.calibration_factor = 1.25;
  c.calibration_source = "fitted on room (calibration.json)";
  c.engines = {{"ss", 150, 2.5, 66.7, 140, 8, 2}, {"fusion", 75, 1.25, 33.3, 60, 10, 5}};
  c.actions = {{"ss", "accept", 6000000, 15.5, 93, 41.3},
               {"fusion", "point_evaluation", 10800, 8.25, 0.0891, 0.04}};
  r.construction = c;
  PhaseReport q = c;
  q.corner = "query";
  q.vdd_v = 0.95;
  q.freq_hz = 250e6;
  q.cycles = 750000;
  q.seconds = 0.003;
  q.energy_uj = 17.25;
  q.total_mw = 5.75;
  q.calibration_status = "predicted";
  q.peripheral_idle_mw = 85;
  q.engines = {{"regression", 12, 4, 69.6, 11, 0.5, 0.5},
               {"cache", 5.25, 1.75, 30.4, 5, 0.125, 0.125}};
  q.actions = {{"regression", "evaluation", 760000, 8.875, 6.745, 39.1}};
  r.query = q;
  r.caches = {{"construction", 900, 100, 450, 50}, {"query", 1800, 200, 0, 0}};
  r.buses = {{"construction", 750000, 7500000, 400000, 50000}};
  r.map = MapReport{67584, 300, 120, 560};
  r.accuracy.auc_ray = 0.953125;
  r.accuracy.ray_labels = 12000;
  r.host.wall_seconds = 2.5;
  r.host.simulated_cycles_per_second = 3300000;
  r.frame_clock_hz = 125e6;
  r.frame_cycles = {375000, 380000, 370000, 390000};
  r.area = AreaReport{2.5,    1.25,
                      620.5,  0.125,
                      824426, {{"ss", true, 0.125, 2.75, 0.0075}, {"glb", false, 0, 512, 1.3125}}};
  addPaperRows(r);
  r.versions = {{"gleanmer-vp", "0.1.0"}, {"tables", "0123456789abcdef"}};
  r.config = nlohmann::ordered_json::parse(
      R"({"accel": {"cache": {"size_kb": 44}}, "clocks": {"construction_hz": 125000000}})");
  r.notes = {"city and forest are predictions with the factor fitted on room"};
  r.cross_section_png = "cross_section.png";
  return r;
}

void checkGolden(const std::string& name, const std::string& actual) {
  const auto path = kGolden / name;
  if (const char* u = std::getenv("GLEANMER_UPDATE_GOLDEN"); u && std::string(u) == "1") {
    writeTextFile(path, actual);
  }
  ASSERT_TRUE(std::filesystem::exists(path))
      << path << " missing; run with GLEANMER_UPDATE_GOLDEN=1";
  EXPECT_EQ(testing::readText(path), actual) << "golden " << path << " differs";
}

TEST(ReportWriter, MarkdownMatchesGolden) {
  checkGolden("report.md", reportMarkdown(fixedReport()));
}

TEST(ReportWriter, JsonMatchesGolden) {
  checkGolden("report.json", reportJsonText(fixedReport()));
}

TEST(ReportWriter, DerivedFiguresComeFromThePhases) {
  const RunReport r = fixedReport();
  EXPECT_DOUBLE_EQ(*r.fps(), 20 / 0.06);
  EXPECT_DOUBLE_EQ(*r.cps(), 4000 / 0.003);
  EXPECT_DOUBLE_EQ(*r.energyPerFrameUj(), 225.0 / 20);
  EXPECT_DOUBLE_EQ(*r.energyPerQueryNj(), 17.25 * 1e3 / 4000);
  EXPECT_EQ(r.map->metricBytes(), 88u * 420 + 40u * 560);
  // Paper rows: fps, construction mW, cps, query mW, map KB, AUC for room.
  ASSERT_EQ(r.paper.size(), 6u);
  EXPECT_EQ(r.paper[1].metric, "construction power");
  EXPECT_EQ(r.paper[1].paper, 3.7);
  EXPECT_EQ(r.paper[1].status, "calibrated");
  EXPECT_NEAR(r.paper[1].errorPercent(), 100 * (3.75 - 3.7) / 3.7, 1e-12);
  RunReport other = r;
  other.scenario = "lab";
  other.paper.clear();
  addPaperRows(other);
  EXPECT_TRUE(other.paper.empty());
}

TEST(ReportWriter, PaperComparisonSaysWhenTheRunCoveredPartOfTheSequence) {
  RunReport r = fixedReport();
  const std::string caveat = paperCaveat(r);
  EXPECT_NE(caveat.find("covered 20 of the sequence's 1360 frames (1.5 %)"), std::string::npos)
      << caveat;
  EXPECT_NE(reportMarkdown(r).find(caveat), std::string::npos);
  r.throughput.frames = 1360;  // the whole sequence
  EXPECT_EQ(paperCaveat(r), "");
  r.throughput.frames = 20;
  r.throughput.sequence_frames = 0;  // not known (a recorded sequence, an older report)
  EXPECT_EQ(paperCaveat(r), "");
  r.throughput.sequence_frames = 1360;
  r.paper.clear();  // no paper figures for this scene: nothing to qualify
  EXPECT_EQ(paperCaveat(r), "");
}

TEST(ReportWriter, JsonRoundTrips) {
  const RunReport r = fixedReport();
  const nlohmann::json j = nlohmann::json::parse(reportJsonText(r));
  const RunReport back = runReportFromJson(j);
  EXPECT_EQ(nlohmann::json::parse(reportJsonText(back)), j);
}

TEST(ReportWriter, MalformedReportJsonNamesTheKey) {
  nlohmann::json j = nlohmann::json::parse(reportJsonText(fixedReport()));
  j["power"]["construction"]["average_mw"] = "high";
  try {
    runReportFromJson(j);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("power.construction.average_mw"), std::string::npos)
        << e.what();
  }
}

TEST(ReportWriter, AbsentFiguresAreNullAndDashes) {
  RunReport r;
  r.tool = "gleanmer-ref";
  r.scenario = "room";
  r.throughput.frames = 10;
  r.throughput.fps = 400;  // host-measured, no phases
  const auto j = toJson(r);
  EXPECT_TRUE(j["power"]["construction"].is_null());
  EXPECT_TRUE(j["throughput"]["energy_per_frame_uj"].is_null());
  EXPECT_EQ(j["throughput"]["fps"], 400);
  const std::string md = reportMarkdown(r);
  EXPECT_NE(md.find("| Throughput | 400.0 fps | - cps |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Power (mW) | - | - |"), std::string::npos);
}

TEST(ReportWriter, WritesTheFilesWithData) {
  const auto dir = testing::scratchDir("out");
  const auto files = writeReport(fixedReport(), dir / "run");
  ASSERT_EQ(files.size(), 6u);
  for (const char* name : {"report.json", "report.md", "report.html", "power_per_engine.svg",
                           "frame_time.svg", "cache_hit_rate.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "run" / name)) << name;
  }
  RunReport empty;
  const auto few = writeReport(empty, dir / "empty");
  EXPECT_EQ(few.size(), 3u);  // json, md and html only: no data for plots
  EXPECT_THROW(writeReport(empty, "/proc/no/such/dir"), std::runtime_error);
}

int countOf(const std::string& s, const std::string& what);

// report.html is report.md on one page: the same numbers, the plots inline, the cross-section
// from the report's folder (SVG inline, PNG as a data: URI), nothing fetched.
TEST(ReportWriter, HtmlHasTheMarkdownsNumbersAndThePicturesInline) {
  RunReport r = fixedReport();
  const auto dir = testing::scratchDir("html");
  const std::string html = reportHtml(r, dir);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<td class=\"num\">333.3 fps</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td class=\"num\">3.750 (calibrated)</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"num\">66.0 KB</td>"), std::string::npos);  // map in buffer
  EXPECT_NE(html.find(powerPerEngineSvg(r)), std::string::npos);
  EXPECT_NE(html.find(frameTimeSvg(r)), std::string::npos);
  EXPECT_NE(html.find(cacheHitRateSvg(r)), std::string::npos);
  EXPECT_NE(html.find("(picture cross_section.png not available)"), std::string::npos);
  EXPECT_NE(html.find("&quot;size_kb&quot;: 44"), std::string::npos);  // the configuration
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  writeTextFile(dir / "cross_section.png", std::string("\x89PNG\r\n", 6));
  EXPECT_NE(reportHtml(r, dir).find("src=\"data:image/png;base64,iVBORw0K\""), std::string::npos);
  r.cross_section_png = "cross_section.svg";
  writeTextFile(dir / "cross_section.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\">cut</svg>\n");
  EXPECT_NE(
      reportHtml(r, dir).find("<figure>\n<svg xmlns=\"http://www.w3.org/2000/svg\">cut</svg>"),
      std::string::npos);
  r.cross_section_png = "../cross_section.svg";  // only files of the report's own folder
  EXPECT_EQ(reportHtml(r, dir / "sub").find(">cut<"), std::string::npos);
}

int countOf(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1))
    ++n;
  return n;
}

TEST(Svg, BarChartHasOneBarPerValueAndEscapesText) {
  BarChart c;
  c.title = "a < b & c";
  c.y_label = "mW";
  c.categories = {"x", "y", "z"};
  c.series = {{"s1", {1, 2, std::nan("")}}, {"s2", {0.5, 0.25, 3}}};
  const std::string svg = barChartSvg(c);
  EXPECT_EQ(svg.rfind("<svg ", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(countOf(svg, "<title>"), 5);  // the NaN bar is missing
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  EXPECT_EQ(svg, barChartSvg(c));  // deterministic
}

TEST(Svg, LineChartPlotsEveryPoint) {
  LineChart c;
  c.title = "t";
  c.series = {{"frames", {0, 1, 2, 3}, {3, 2.5, 4, 3.5}}};
  const std::string svg = lineChartSvg(c);
  const auto start = svg.find("points=\"");
  ASSERT_NE(start, std::string::npos);
  const auto end = svg.find('"', start + 8);
  EXPECT_EQ(countOf(svg.substr(start + 8, end - start - 8), ","), 4);
}

TEST(Svg, ReportPlotsNameTheirContent) {
  const RunReport r = fixedReport();
  const std::string power = powerPerEngineSvg(r);
  EXPECT_NE(power.find("construction (3.750 mW)"), std::string::npos);
  EXPECT_NE(power.find("regression"), std::string::npos);
  const std::string cache = cacheHitRateSvg(r);
  EXPECT_NE(cache.find("reads: 90"), std::string::npos) << cache;
  EXPECT_NE(frameTimeSvg(r).find("Construction time per frame"), std::string::npos);
}

// The report's plots keep their texts apart and inside, the frame axis has integer ticks, the
// legends name the phases.
TEST(Svg, ReportPlotsAreReadable) {
  RunReport r = fixedReport();
  // As many engines as the chip has, with values from 3 mW down to a few µW.
  r.construction->engines.clear();
  for (const char* e : {"cpu", "sram", "depth_decoder", "ss", "sf", "fgbg", "fusion", "rtree",
                        "cache", "glb", "interconnect", "regression", "io"})
    r.construction->engines.push_back(
        {e, 10, 3.0 / (1 + r.construction->engines.size() * 7.0), 5, 1, 1, 1});
  r.frame_cycles.assign(37, 375000);
  for (const std::string& svg : {powerPerEngineSvg(r), frameTimeSvg(r), cacheHitRateSvg(r)}) {
    svg_check::expectReadable(svg);
  }
  for (const std::string& t : svg_check::ofClass(frameTimeSvg(r), "tick-x"))
    EXPECT_EQ(t.find('.'), std::string::npos) << t;
  EXPECT_EQ(svg_check::ofClass(cacheHitRateSvg(r), "legend"),
            (std::vector<std::string>{"construction", "query"}));
}

TEST(Svg, OccupancyGridColoursAndRuns) {
  OccupancyGrid g;
  g.title = "slice";
  g.columns = 4;
  g.rows = 2;
  g.x_min = 0;
  g.x_max = 4;
  g.y_min = 0;
  g.y_max = 2;
  // Row 0: free, free, unexplored, occupied; row 1: missing, then three at 0.75.
  g.values = {0.0, 0.0, 0.5, 1.0, std::nan(""), 0.75, 0.75, 0.75};
  const std::string svg = occupancyGridSvg(g);
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1))
      ++n;
    return n;
  };
  EXPECT_EQ(count("fill=\"#0000ff\""), 1u);  // the two free cells are one run
  EXPECT_EQ(count("fill=\"#ffff00\""), 1u);  // unexplored
  EXPECT_EQ(count("fill=\"#ff0000\""), 1u);  // occupied
  EXPECT_EQ(count("fill=\"#808080\""), 1u);  // NaN: grey
  EXPECT_EQ(count("fill=\"#ff8000\""), 1u);  // 0.75: halfway yellow -> red, one run of three
  EXPECT_NE(svg.find("slice"), std::string::npos);
  EXPECT_EQ(svg, occupancyGridSvg(g));  // deterministic
  g.values.pop_back();
  EXPECT_THROW(occupancyGridSvg(g), std::invalid_argument);
}

}  // namespace
}  // namespace gleanmer::power

namespace gleanmer::power {
namespace {

using namespace gleanmer::report;

TEST(ProgressBar, DrawsOnATerminalOnly) {
  std::ostringstream tty, pipe;
  ProgressBar on(tty, true, 10);
  ProgressBar off(pipe, false, 10);
  on.min_interval = 0;
  for (int i = 1; i <= 10; ++i) {
    on.update(i, i / 331.0, 0.1 * i);
    off.update(i, i / 331.0, 0.1 * i);
  }
  on.finish();
  off.finish();
  EXPECT_TRUE(pipe.str().empty());
  EXPECT_NE(
      tty.str().find("\r[##########          ] 5/10 frames, 331.0 simulated frames/s, ETA 0 s"),
      std::string::npos)
      << tty.str();
  EXPECT_EQ(tty.str().back(), '\n');
  ProgressBar slow(tty, true, 100);
  EXPECT_EQ(slow.line(25, 0.5, 10),
            "[#####               ] 25/100 frames, 50.0 simulated frames/s, ETA 30 s");
}

TEST(ProgressBar, RedrawsAtMostEveryInterval) {
  std::ostringstream tty;
  ProgressBar p(tty, true, 1000);
  p.min_interval = 1.0;
  for (int i = 1; i <= 999; ++i)
    p.update(i, i / 100.0, i * 0.01);  // 10 host seconds in total
  p.update(1000, 10, 10.0);            // the last item is always drawn
  int draws = 0;
  for (char c : tty.str())
    draws += c == '\r';
  EXPECT_GE(draws, 10);
  EXPECT_LE(draws, 12);
}

TEST(ReportWriter, TableVersionsNameTheFiles) {
  RunReport r;
  addTableVersions(r, loadEnergyTable(defaultCornerFile("construction"), chipArchitecture()));
  EXPECT_EQ(r.versions.size(), 3u);
  EXPECT_EQ(r.versions.count("power.construction.json"), 1u);
  EXPECT_EQ(r.versions.at("power.actions.json").size(), 16u);
}

}  // namespace
}  // namespace gleanmer::power
