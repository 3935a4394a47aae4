#pragma once
// A small SVG writer for the report plots (bar, line, scatter and tornado charts). Output is
// deterministic: fixed number formatting, no timestamps, elements in input order.
//
// Layout rules (bar, line and scatter charts): axis ticks are "nice" (1, 2 or 5 x 10^k; integer
// axes only integers), margins come from the estimated widths of the labels they hold, legends sit
// between the title and the plot, value labels turn vertical or are left out when they would touch
// each other. Every <text> of these charts carries a class (title, legend, tick-x, tick-y,
// axis-label, category, value, point-label, point-key), x, y, font-size and text-anchor (and
// rotate(a x y) when turned), so a reader of the file can recompute its box with
// estimatedTextWidth.
#include <string>
#include <vector>

namespace gleanmer::report {

struct BarSeries {
  std::string name;            // legend entry (may be empty for a single series)
  std::vector<double> values;  // one per category; NaN = missing (no bar)
};

struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;  // grouped bars, one colour per series
  double reference_line = 0;      // draw a dashed horizontal line at this value when > 0
  int value_digits = 3;           // significant digits of the value labels
};

struct LineSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<LineSeries> series;
  bool integer_x = false;  // x ticks at integers only (frame numbers)
};

// Points with a label each (e.g. one per sweep point: energy against throughput). The points that
// no other point beats on both axes form the Pareto front: drawn filled and joined by a dashed
// line (class="pareto"); the others hollow (class="dominated"). A label that finds no free place
// next to its point is replaced by its number, and the numbers are listed under the plot.
struct ScatterPoint {
  std::string label;
  double x = 0;
  double y = 0;
};

struct ScatterChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<ScatterPoint> points;  // NaN coordinates = not drawn
  bool x_higher_is_better = true;    // e.g. fps
  bool y_higher_is_better = false;   // e.g. energy per frame
};

// front[i]: no other point is at least as good on both axes and better on one. NaN points are
// never on the front.
std::vector<bool> paretoFront(const std::vector<ScatterPoint>& points, bool x_higher_is_better,
                              bool y_higher_is_better);

// An occupancy map slice (e.g. the cross-section of a Gaussian map at one height): one cell per
// value, coloured as the paper's Fig. 9 (0 free blue -> 0.5 unexplored yellow -> 1 occupied red,
// linear in between; NaN grey), row 0 at the top (max y), column 0 at the left (min x).
struct OccupancyGrid {
  std::string title;
  int columns = 0;
  int rows = 0;
  double x_min = 0, x_max = 0;  // extent of the columns (m)
  double y_min = 0, y_max = 0;  // extent of the rows (m)
  std::vector<double> values;   // rows x columns, row-major; occupancy probability in [0, 1]
};

// A tornado chart: one row per item, top to bottom in the given order (sort before), each row a
// pair of horizontal bars from 0 to the change of one figure when the item moves down (upper bar)
// and up (lower bar); a change below 0 extends left, above 0 right. NaN = no bar (the row says
// why in its note). Every row is a <g class="tornado-row" data-label="..."> element.
struct TornadoRow {
  std::string label;
  double low = 0;        // change for the downward move; NaN = none
  double high = 0;       // change for the upward move; NaN = none
  std::string low_note;  // shown instead of a bar when `low` is NaN (e.g. "failed")
  std::string high_note;
};

struct TornadoChart {
  std::string title;
  std::string x_label;               // e.g. "change of fps (%)"
  std::string low_name = "-50 %";    // legend of the upper bars
  std::string high_name = "+100 %";  // legend of the lower bars
  std::vector<TornadoRow> rows;
};

std::string barChartSvg(const BarChart& chart);
// Throws std::invalid_argument when values.size() != rows * columns.
std::string occupancyGridSvg(const OccupancyGrid& grid);
std::string lineChartSvg(const LineChart& chart);
std::string scatterChartSvg(const ScatterChart& chart);
std::string tornadoChartSvg(const TornadoChart& chart);
std::string svgEscape(const std::string& text);

// The width in px the charts assume for `text` (UTF-8) at `font_size` in a sans-serif font: a
// per-character estimate on the wide side (narrow punctuation, wide capitals and m/w).
double estimatedTextWidth(const std::string& text, double font_size);

// Tick values for an axis over [lo, hi]: a step of 1, 2 or 5 x 10^k giving at most `max_ticks`
// ticks (at least 1 when `integer`), from a multiple of the step at or below lo to one at or above
// hi. lo == hi gives a range of one step around it.
std::vector<double> niceTicks(double lo, double hi, int max_ticks, bool integer);

}  // namespace gleanmer::report
