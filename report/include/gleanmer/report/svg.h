#pragma once
// A small SVG writer for the report plots (bar charts and line charts). Output is deterministic:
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

std::string barChartSvg(const BarChart& chart);
// Throws std::invalid_argument when values.size() != rows * columns.
std::string occupancyGridSvg(const OccupancyGrid& grid);
std::string lineChartSvg(const LineChart& chart);
std::string svgEscape(const std::string& text);

}  // namespace gleanmer::report
