// The charts read back from their SVG text: the labels say what was plotted, ticks are nice (and
// integers on integer axes), and no two texts overlap or leave the picture, by the library's own
// width estimate (estimatedTextWidth) and the attributes every <text> carries.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gleanmer/report/svg.h"
#include "svg_text_boxes.h"

namespace gleanmer::report {
namespace {

using namespace gleanmer::report::svg_check;

bool isNiceStep(double step) {
  const double mag = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  const double m = step / mag;
  return std::abs(m - 1) < 1e-6 || std::abs(m - 2) < 1e-6 || std::abs(m - 5) < 1e-6;
}

void expectNiceTicks(const std::vector<std::string>& ticks, bool integers) {
  ASSERT_GE(ticks.size(), 2u);
  std::vector<double> v;
  for (const std::string& t : ticks) {
    if (integers) {
      EXPECT_EQ(t.find('.'), std::string::npos) << "tick " << t << " is no integer";
    }
    v.push_back(std::stod(t));
  }
  ASSERT_GE(v.size(), 2u);
  const double step = v[1] - v[0];
  EXPECT_TRUE(isNiceStep(step)) << step;
  for (std::size_t i = 1; i < v.size(); ++i)
    EXPECT_NEAR(v[i] - v[i - 1], step, 1e-9);
}

// The checks themselves see overlaps (also of turned texts) and clipping.
TEST(SvgLayout, ChecksFindOverlapAndClipping) {
  const std::string head =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"200\" height=\"100\" "
      "viewBox=\"0 0 200 100\">\n";
  auto text = [](double x, double y, const char* anchor, double rotate, const char* s) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "<text class=\"t\" x=\"%g\" y=\"%g\" font-size=\"12\" text-anchor=\"%s\" "
                  "transform=\"rotate(%g %g %g)\">%s</text>\n",
                  x, y, anchor, rotate, x, y, s);
    return std::string(buf);
  };
  EXPECT_EQ(problems(head + text(10, 20, "start", 0, "apart") + text(10, 60, "start", 0, "apart") +
                     "</svg>"),
            std::vector<std::string>{});
  EXPECT_EQ(
      problems(head + text(10, 20, "start", 0, "one") + text(20, 24, "start", 0, "two") + "</svg>")
          .size(),
      1u);
  EXPECT_EQ(problems(head + text(195, 20, "start", 0, "clipped") + "</svg>").size(), 1u);
  EXPECT_EQ(problems(head + text(10, 20, "end", 0, "clipped") + "</svg>").size(), 1u);
  // Two labels slanted at 45 degrees side by side: apart at 20 px, overlapping at 8 px.
  EXPECT_EQ(problems(head + text(100, 40, "end", -45, "slanted") +
                     text(120, 40, "end", -45, "slanted") + "</svg>"),
            std::vector<std::string>{});
  EXPECT_EQ(problems(head + text(100, 40, "end", -45, "slanted") +
                     text(108, 40, "end", -45, "slanted") + "</svg>")
                .size(),
            1u);
}

TEST(NiceTicks, StepsAreOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_EQ(niceTicks(0, 1, 6, true), (std::vector<double>{0, 1}));
  EXPECT_EQ(niceTicks(0, 19, 6, true), (std::vector<double>{0, 5, 10, 15, 20}));
  const std::vector<double> t = niceTicks(0, 5.8, 6, true);
  for (double v : t)
    EXPECT_EQ(v, std::round(v)) << v;
  EXPECT_EQ(t.back(), 6);
  const std::vector<double> f = niceTicks(0, 0.37, 6, false);
  ASSERT_EQ(f.size(), 5u);
  EXPECT_NEAR(f[1], 0.1, 1e-12);
  EXPECT_NEAR(f.back(), 0.4, 1e-12);
  EXPECT_EQ(niceTicks(3, 3, 6, true), (std::vector<double>{2, 3, 4}));
  const std::vector<double> g = niceTicks(117, 1234, 7, false);
  EXPECT_LE(g.size(), 7u);
  EXPECT_LE(g.front(), 117);
  EXPECT_GE(g.back(), 1234);
  EXPECT_TRUE(isNiceStep(g[1] - g[0]));
}

TEST(SvgLayout, FrameAxisHasIntegerTicks) {
  for (int frames : {2, 6, 20, 120}) {
    LineChart c;
    c.title = "Construction time per frame";
    c.x_label = "frame";
    c.y_label = "ms";
    c.integer_x = true;
    LineSeries s;
    s.name = "125 MHz";
    for (int i = 0; i < frames; ++i) {
      s.x.push_back(i);
      s.y.push_back(2.5 + 0.1 * (i % 3));
    }
    c.series = {s};
    const std::string svg = lineChartSvg(c);
    SCOPED_TRACE(frames);
    expectNiceTicks(ofClass(svg, "tick-x"), true);
    expectNiceTicks(ofClass(svg, "tick-y"), false);
    EXPECT_EQ(ofClass(svg, "legend"), std::vector<std::string>{"125 MHz"});
    expectReadable(svg);
  }
}

// A sweep's comparison: many metrics, five runs named by their setting.
TEST(SvgLayout, ManyGroupsKeepLabelsApartAndInside) {
  BarChart c;
  c.title = "room-cache: ratio to size_kb=0";
  c.y_label = "ratio to baseline";
  c.reference_line = 1;
  c.categories = {"fps",
                  "construction_mw",
                  "energy_per_frame_uj",
                  "cps",
                  "query_mw",
                  "energy_per_query_nj",
                  "cache_hit_rate_construction",
                  "cache_hit_rate_query",
                  "bus_utilisation_construction",
                  "map_kb",
                  "map_metric_kb",
                  "gaussians_occupied",
                  "gaussians_free",
                  "auc",
                  "accelerator_mm2",
                  "area_mm2"};
  for (int kb : {0, 8, 16, 32, 44}) {
    BarSeries s;
    s.name = "size_kb=" + std::to_string(kb);
    for (std::size_t i = 0; i < c.categories.size(); ++i)
      s.values.push_back(1 + 0.37 * kb / 44.0 * static_cast<double>(i % 4) - 0.01 * kb);
    c.series.push_back(s);
  }
  const std::string svg = barChartSvg(c);
  EXPECT_EQ(ofClass(svg, "legend"),
            (std::vector<std::string>{"size_kb=0", "size_kb=8", "size_kb=16", "size_kb=32",
                                      "size_kb=44"}));
  EXPECT_EQ(ofClass(svg, "category"), c.categories);
  expectNiceTicks(ofClass(svg, "tick-y"), false);
  expectReadable(svg);
}

TEST(SvgLayout, FewBarsCarryTheirValuesAndTheLegendIsAboveThePlot) {
  BarChart c;
  c.title = "Gaussian cache hit rate";
  c.y_label = "hit rate (%)";
  c.categories = {"reads", "writes", "all"};
  c.series = {{"construction", {99.5, 98.25, 99.125}}, {"query", {100, std::nan(""), 100}}};
  const std::string svg = barChartSvg(c);
  EXPECT_EQ(ofClass(svg, "value").size(), 5u);  // one per bar, the NaN bar has none
  EXPECT_EQ(ofClass(svg, "legend"), (std::vector<std::string>{"construction", "query"}));
  expectReadable(svg);
  // The legend sits above the tallest bar (100 %), not over it.
  double legend_bottom = 0, bar_top = 1e9;
  for (const Text& t : texts(svg))
    if (t.cls == "legend") legend_bottom = std::max(legend_bottom, t.y + 0.25 * t.size);
  for (std::size_t p = svg.find("<rect x="); p != std::string::npos;
       p = svg.find("<rect x=", p + 1))
    if (svg.compare(svg.find('>', p) + 1, 7, "<title>") == 0)
      bar_top = std::min(bar_top, std::stod(attribute(svg.substr(p, svg.find('>', p) - p), "y")));
  EXPECT_LT(legend_bottom, bar_top);
}

TEST(SvgLayout, DenseValueLabelsTurnOrGo) {
  BarChart c;
  c.title = "t";
  for (int i = 0; i < 40; ++i)
    c.categories.push_back(std::string(1, static_cast<char>('a' + i % 26)) + std::to_string(i));
  c.series = {{"a", {}}, {"b", {}}, {"c", {}}};
  for (auto& s : c.series)
    for (int i = 0; i < 40; ++i)
      s.values.push_back(12345.678 + i);
  expectReadable(barChartSvg(c));
}

TEST(Pareto, FrontIsThePointsNoOtherBeatsOnBothAxes) {
  // x = fps (higher better), y = energy (lower better).
  const std::vector<ScatterPoint> p = {{"a", 100, 10}, {"b", 200, 12}, {"c", 150, 15},
                                       {"d", 200, 20}, {"e", 50, 9},   {"f", std::nan(""), 1},
                                       {"g", 100, 10}};
  const std::vector<bool> f = paretoFront(p, true, false);
  EXPECT_EQ(f, (std::vector<bool>{true, true, false, false, true, false, true}));
  // Both higher-better: only the top-right point.
  EXPECT_EQ(paretoFront({{"a", 1, 1}, {"b", 2, 2}}, true, true), (std::vector<bool>{false, true}));
}

TEST(Pareto, PlotMarksTheFrontAndLabelsEveryPoint) {
  ScatterChart c;
  c.title = "room-cache: construction energy per frame against construction throughput";
  c.x_label = "construction throughput (fps)";
  c.y_label = "construction energy per frame (µJ)";
  const int kbs[] = {0, 8, 16, 32, 44};
  const double fps[] = {120, 180, 230, 260, 262}, uj[] = {20, 24, 27, 26.5, 35};
  for (int i = 0; i < 5; ++i)
    c.points.push_back({"size_kb=" + std::to_string(kbs[i]), fps[i], uj[i]});
  const std::string svg = scatterChartSvg(c);
  std::size_t pareto = 0, dominated = 0;
  for (std::size_t p = svg.find("<circle class=\"pareto\""); p != std::string::npos;
       p = svg.find("<circle class=\"pareto\"", p + 1))
    ++pareto;
  for (std::size_t p = svg.find("<circle class=\"dominated\""); p != std::string::npos;
       p = svg.find("<circle class=\"dominated\"", p + 1))
    ++dominated;
  EXPECT_EQ(pareto, 4u);
  EXPECT_EQ(dominated, 1u);  // 16 KB: 32 KB is faster and needs less energy
  EXPECT_NE(svg.find("<polyline class=\"pareto\""), std::string::npos);
  std::vector<std::string> labels = ofClass(svg, "point-label");
  std::sort(labels.begin(), labels.end());
  EXPECT_EQ(labels, (std::vector<std::string>{"size_kb=0", "size_kb=16", "size_kb=32", "size_kb=44",
                                              "size_kb=8"}));
  expectNiceTicks(ofClass(svg, "tick-x"), false);
  expectReadable(svg);
}

TEST(Pareto, CrowdedPointsAreNumberedAndListed) {
  ScatterChart c;
  c.title = "crowded";
  for (int i = 0; i < 12; ++i)
    c.points.push_back({"accel.cache.size_kb=" + std::to_string(i), 100 + 0.01 * i, 5 + 0.01 * i});
  c.points.push_back({"far", 300, 1});
  const std::string svg = scatterChartSvg(c);
  // Every point's label is either beside it or in the key under the plot.
  const std::vector<std::string> beside = ofClass(svg, "point-label");
  const std::vector<std::string> key = ofClass(svg, "point-key");
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const std::string& l = c.points[i].label;
    const bool there =
        std::find(beside.begin(), beside.end(), l) != beside.end() ||
        std::find(key.begin(), key.end(), std::to_string(i + 1) + ": " + l) != key.end();
    EXPECT_TRUE(there) << l;
  }
  EXPECT_FALSE(key.empty());
  expectReadable(svg);
}

TEST(SvgLayout, OccupancyGridNamesItsExtentInMetres) {
  OccupancyGrid g;
  g.title = "Occupancy cross-section at z = 1.60 m";
  g.columns = 3;
  g.rows = 2;
  g.x_min = 3.027341;
  g.x_max = 6.189652;
  g.y_min = -0.360841;
  g.y_max = 3.027341;
  g.values = {0, 0.5, 1, 1, 0.5, 0};
  const std::string svg = occupancyGridSvg(g);
  EXPECT_EQ(ofClass(svg, "tick-x"), (std::vector<std::string>{"x 3.03 m", "x 6.19 m"}));
  EXPECT_EQ(ofClass(svg, "tick-y"), (std::vector<std::string>{"y 3.03 m", "y -0.36 m"}));
  expectReadable(svg);
}

}  // namespace
}  // namespace gleanmer::report
