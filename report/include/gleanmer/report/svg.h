#pragma once
// A small SVG writer for the report plots (bar, line and tornado charts). Output is deterministic:
// fixed number formatting, no timestamps, elements in input order.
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
};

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
std::string tornadoChartSvg(const TornadoChart& chart);
std::string svgEscape(const std::string& text);

}  // namespace gleanmer::report
