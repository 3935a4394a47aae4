#include "gleanmer/report/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gleanmer::report {

namespace {

constexpr double kWidth = 720;
constexpr double kHeight = 420;
constexpr double kLeft = 70;
constexpr double kRight = 20;
constexpr double kTop = 40;
constexpr double kBottom = 110;

const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                          "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string digits(int n, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", n, v);
  return buf;
}

std::string general(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A "nice" upper bound and tick step for [0, max].
void niceScale(double max, double& top, double& step) {
  if (!(max > 0) || !std::isfinite(max)) max = 1;
  const double raw = max / 5;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  step = (norm <= 1 ? 1 : norm <= 2 ? 2 : norm <= 5 ? 5 : 10) * mag;
  top = std::ceil(max / step) * step;
}

void header(std::ostringstream& os, const std::string& title) {
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
     << "\" viewBox=\"0 0 " << kWidth << ' ' << kHeight
     << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  os << "<text x=\"" << num(kWidth / 2) << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
     << svgEscape(title) << "</text>\n";
}

void yAxis(std::ostringstream& os, double top, double step, const std::string& label) {
  const double plot_h = kHeight - kTop - kBottom;
  for (double v = 0; v <= top * (1 + 1e-9); v += step) {
    const double y = kTop + plot_h * (1 - v / top);
    os << "<line x1=\"" << num(kLeft) << "\" y1=\"" << num(y) << "\" x2=\"" << num(kWidth - kRight)
       << "\" y2=\"" << num(y) << "\" stroke=\"#dddddd\"/>\n";
    os << "<text x=\"" << num(kLeft - 6) << "\" y=\"" << num(y + 4) << "\" text-anchor=\"end\">"
       << svgEscape(general(v)) << "</text>\n";
  }
  os << "<line x1=\"" << num(kLeft) << "\" y1=\"" << num(kTop) << "\" x2=\"" << num(kLeft)
     << "\" y2=\"" << num(kTop + plot_h) << "\" stroke=\"black\"/>\n";
  os << "<line x1=\"" << num(kLeft) << "\" y1=\"" << num(kTop + plot_h) << "\" x2=\""
     << num(kWidth - kRight) << "\" y2=\"" << num(kTop + plot_h) << "\" stroke=\"black\"/>\n";
  os << "<text transform=\"translate(16," << num(kTop + plot_h / 2)
     << ") rotate(-90)\" text-anchor=\"middle\">" << svgEscape(label) << "</text>\n";
}

}  // namespace

std::string svgEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string barChartSvg(const BarChart& chart) {
  std::ostringstream os;
  header(os, chart.title);
  double max = chart.reference_line;
  for (const BarSeries& s : chart.series)
    for (double v : s.values)
      if (std::isfinite(v)) max = std::max(max, v);
  double top = 1, step = 1;
  niceScale(max, top, step);
  yAxis(os, top, step, chart.y_label);
  const double plot_w = kWidth - kLeft - kRight;
  const double plot_h = kHeight - kTop - kBottom;
  const std::size_t n = std::max<std::size_t>(chart.categories.size(), 1);
  const std::size_t m = std::max<std::size_t>(chart.series.size(), 1);
  const double group_w = plot_w / static_cast<double>(n);
  const double bar_w = group_w * 0.8 / static_cast<double>(m);
  for (std::size_t c = 0; c < chart.categories.size(); ++c) {
    const double gx = kLeft + group_w * static_cast<double>(c);
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      if (c >= chart.series[s].values.size()) continue;
      const double v = chart.series[s].values[c];
      if (!std::isfinite(v)) continue;
      const double h = plot_h * std::max(v, 0.0) / top;
      const double x = gx + group_w * 0.1 + bar_w * static_cast<double>(s);
      os << "<rect x=\"" << num(x) << "\" y=\"" << num(kTop + plot_h - h) << "\" width=\""
         << num(bar_w) << "\" height=\"" << num(h) << "\" fill=\"" << kColours[s % 10]
         << "\"><title>" << svgEscape(chart.categories[c]) << ": "
         << svgEscape(digits(chart.value_digits, v)) << "</title></rect>\n";
      os << "<text x=\"" << num(x + bar_w / 2) << "\" y=\"" << num(kTop + plot_h - h - 3)
         << "\" text-anchor=\"middle\" font-size=\"9\">" << svgEscape(digits(chart.value_digits, v))
         << "</text>\n";
    }
    const double lx = gx + group_w / 2;
    const double ly = kTop + plot_h + 12;
    os << "<text transform=\"translate(" << num(lx) << ',' << num(ly)
       << ") rotate(35)\" text-anchor=\"start\">" << svgEscape(chart.categories[c]) << "</text>\n";
  }
  if (chart.reference_line > 0) {
    const double y = kTop + plot_h * (1 - chart.reference_line / top);
    os << "<line x1=\"" << num(kLeft) << "\" y1=\"" << num(y) << "\" x2=\"" << num(kWidth - kRight)
       << "\" y2=\"" << num(y) << "\" stroke=\"black\" stroke-dasharray=\"4 3\"/>\n";
  }
  double lx = kLeft + 10;
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    if (chart.series[s].name.empty()) continue;
    os << "<rect x=\"" << num(lx) << "\" y=\"30\" width=\"10\" height=\"10\" fill=\""
       << kColours[s % 10] << "\"/>\n";
    os << "<text x=\"" << num(lx + 14) << "\" y=\"39\">" << svgEscape(chart.series[s].name)
       << "</text>\n";
    lx += 14 + 7.0 * static_cast<double>(chart.series[s].name.size()) + 16;
  }
  os << "</svg>\n";
  return os.str();
}

std::string lineChartSvg(const LineChart& chart) {
  std::ostringstream os;
  header(os, chart.title);
  double xmax = 0, ymax = 0, xmin = 0;
  bool first = true;
  for (const LineSeries& s : chart.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (first) xmin = xmax = s.x[i], first = false;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymax = std::max(ymax, s.y[i]);
    }
  }
  if (xmax <= xmin) xmax = xmin + 1;
  double top = 1, step = 1;
  niceScale(ymax, top, step);
  yAxis(os, top, step, chart.y_label);
  const double plot_w = kWidth - kLeft - kRight;
  const double plot_h = kHeight - kTop - kBottom;
  auto px = [&](double x) { return kLeft + plot_w * (x - xmin) / (xmax - xmin); };
  auto py = [&](double y) { return kTop + plot_h * (1 - y / top); };
  for (int t = 0; t <= 5; ++t) {
    const double x = xmin + (xmax - xmin) * t / 5.0;
    os << "<text x=\"" << num(px(x)) << "\" y=\"" << num(kTop + plot_h + 16)
       << "\" text-anchor=\"middle\">" << svgEscape(general(std::round(x * 100) / 100))
       << "</text>\n";
  }
  os << "<text x=\"" << num(kLeft + plot_w / 2) << "\" y=\"" << num(kTop + plot_h + 36)
     << "\" text-anchor=\"middle\">" << svgEscape(chart.x_label) << "</text>\n";
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    const LineSeries& ser = chart.series[s];
    os << "<polyline fill=\"none\" stroke=\"" << kColours[s % 10]
       << "\" stroke-width=\"1.5\" points=\"";
    const char* sep = "";
    for (std::size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i) {
      if (!std::isfinite(ser.x[i]) || !std::isfinite(ser.y[i])) continue;
      os << sep << num(px(ser.x[i])) << ',' << num(py(ser.y[i]));
      sep = " ";
    }
    os << "\"/>\n";
    if (!ser.name.empty()) {
      os << "<text x=\"" << num(kLeft + 10) << "\" y=\""
         << num(kTop + 14 + 14.0 * static_cast<double>(s)) << "\" fill=\"" << kColours[s % 10]
         << "\">" << svgEscape(ser.name) << "</text>\n";
    }
  }
  os << "</svg>\n";
  return os.str();
}

std::string tornadoChartSvg(const TornadoChart& chart) {
  // Rows of fixed height: the chart grows with the number of rows, the label column is fixed.
  constexpr double kRowH = 28, kLabelW = 250, kPad = 20, kTopT = 56, kBottomT = 44;
  const double height = kTopT + kRowH * static_cast<double>(chart.rows.size()) + kBottomT;
  std::ostringstream os;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\""
     << num(height) << "\" viewBox=\"0 0 " << kWidth << ' ' << num(height)
     << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  os << "<text x=\"" << num(kWidth / 2) << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
     << svgEscape(chart.title) << "</text>\n";
  double extent = 0;
  for (const TornadoRow& r : chart.rows) {
    if (std::isfinite(r.low)) extent = std::max(extent, std::abs(r.low));
    if (std::isfinite(r.high)) extent = std::max(extent, std::abs(r.high));
  }
  double top = 1, step = 1;
  niceScale(extent, top, step);
  const double x0 = kLabelW, x1 = kWidth - kPad;
  const double zero = (x0 + x1) / 2, half = (x1 - x0) / 2;
  const double plot_bottom = kTopT + kRowH * static_cast<double>(chart.rows.size());
  auto px = [&](double v) { return zero + half * v / top; };
  for (double v = -top; v <= top * (1 + 1e-9); v += step) {
    const double x = px(std::abs(v) < step * 1e-9 ? 0 : v);
    os << "<line x1=\"" << num(x) << "\" y1=\"" << num(kTopT) << "\" x2=\"" << num(x)
       << "\" y2=\"" << num(plot_bottom) << "\" stroke=\"#dddddd\"/>\n";
    os << "<text x=\"" << num(x) << "\" y=\"" << num(plot_bottom + 14)
       << "\" text-anchor=\"middle\">" << svgEscape(general(std::abs(v) < step * 1e-9 ? 0 : v))
       << "</text>\n";
  }
  os << "<text x=\"" << num(zero) << "\" y=\"" << num(plot_bottom + 32)
     << "\" text-anchor=\"middle\">" << svgEscape(chart.x_label) << "</text>\n";
  // Legend.
  const char* colours[2] = {kColours[0], kColours[1]};
  const std::string names[2] = {chart.low_name, chart.high_name};
  double lx = x0;
  for (int i = 0; i < 2; ++i) {
    os << "<rect x=\"" << num(lx) << "\" y=\"32\" width=\"10\" height=\"10\" fill=\""
       << colours[i] << "\"/>\n";
    os << "<text x=\"" << num(lx + 14) << "\" y=\"41\">" << svgEscape(names[i]) << "</text>\n";
    lx += 14 + 7.0 * static_cast<double>(names[i].size()) + 16;
  }
  for (std::size_t i = 0; i < chart.rows.size(); ++i) {
    const TornadoRow& r = chart.rows[i];
    const double y = kTopT + kRowH * static_cast<double>(i);
    os << "<g class=\"tornado-row\" data-label=\"" << svgEscape(r.label) << "\">\n";
    os << "<text x=\"" << num(x0 - 6) << "\" y=\"" << num(y + kRowH / 2 + 4)
       << "\" text-anchor=\"end\">" << svgEscape(r.label) << "</text>\n";
    const double values[2] = {r.low, r.high};
    const std::string notes[2] = {r.low_note, r.high_note};
    for (int k = 0; k < 2; ++k) {
      const double by = y + 3 + k * (kRowH - 6) / 2;
      const double bh = (kRowH - 6) / 2;
      if (!std::isfinite(values[k])) {
        os << "<text x=\"" << num(zero + 4) << "\" y=\"" << num(by + bh - 2)
           << "\" font-size=\"9\" fill=\"#555555\">" << svgEscape(names[k] + ": " + notes[k])
           << "</text>\n";
        continue;
      }
      const double a = std::min(px(0), px(values[k])), b = std::max(px(0), px(values[k]));
      os << "<rect x=\"" << num(a) << "\" y=\"" << num(by) << "\" width=\"" << num(b - a)
         << "\" height=\"" << num(bh) << "\" fill=\"" << colours[k] << "\"><title>"
         << svgEscape(r.label + " " + names[k] + ": " + digits(3, values[k])) << "</title></rect>\n";
      const bool left = values[k] < 0;
      os << "<text x=\"" << num(left ? a - 3 : b + 3) << "\" y=\"" << num(by + bh - 2)
         << "\" text-anchor=\"" << (left ? "end" : "start") << "\" font-size=\"9\">"
         << svgEscape(digits(3, values[k])) << "</text>\n";
    }
    os << "</g>\n";
  }
  os << "<line x1=\"" << num(zero) << "\" y1=\"" << num(kTopT) << "\" x2=\"" << num(zero)
     << "\" y2=\"" << num(plot_bottom) << "\" stroke=\"black\"/>\n";
  os << "</svg>\n";
  return os.str();
}

std::string occupancyGridSvg(const OccupancyGrid& g) {
  if (g.columns < 0 || g.rows < 0 ||
      g.values.size() != static_cast<std::size_t>(g.columns) * static_cast<std::size_t>(g.rows)) {
    throw std::invalid_argument("occupancy grid: " + std::to_string(g.values.size()) +
                                " values for " + std::to_string(g.rows) + " x " +
                                std::to_string(g.columns) + " cells");
  }
  std::ostringstream os;
  header(os, g.title);
  const double plot_w = kWidth - kLeft - kRight;
  const double plot_h = kHeight - kTop - 60;
  // Square cells, the grid centred in the plot area.
  const double cell =
      (g.columns > 0 && g.rows > 0) ? std::min(plot_w / g.columns, plot_h / g.rows) : 1.0;
  const double w = cell * g.columns, h = cell * g.rows;
  const double x0 = kLeft + (plot_w - w) / 2, y0 = kTop;
  os << "<g shape-rendering=\"crispEdges\">\n";
  auto colour = [&](int r, int c) {
    const double p = g.values[static_cast<std::size_t>(r) * static_cast<std::size_t>(g.columns) +
                              static_cast<std::size_t>(c)];
    int red = 128, green = 128, blue = 128;
    if (std::isfinite(p)) {
      const double q = std::clamp(p, 0.0, 1.0);
      if (q <= 0.5) {  // blue -> yellow
        red = static_cast<int>(std::lround(255 * 2 * q));
        green = red;
        blue = static_cast<int>(std::lround(255 * (1 - 2 * q)));
      } else {  // yellow -> red
        red = 255;
        green = static_cast<int>(std::lround(255 * (2 - 2 * q)));
        blue = 0;
      }
    }
    char fill[8];
    std::snprintf(fill, sizeof fill, "#%02x%02x%02x", red & 0xff, green & 0xff, blue & 0xff);
    return std::string(fill);
  };
  // One rectangle per run of equal colour along a row (keeps large uniform areas small).
  for (int r = 0; r < g.rows; ++r) {
    int c = 0;
    while (c < g.columns) {
      const std::string fill = colour(r, c);
      int end = c + 1;
      while (end < g.columns && colour(r, end) == fill)
        ++end;
      os << "<rect x=\"" << num(x0 + c * cell) << "\" y=\"" << num(y0 + r * cell) << "\" width=\""
         << num(cell * (end - c)) << "\" height=\"" << num(cell) << "\" fill=\"" << fill
         << "\"/>\n";
      c = end;
    }
  }
  os << "</g>\n";
  os << "<rect x=\"" << num(x0) << "\" y=\"" << num(y0) << "\" width=\"" << num(w) << "\" height=\""
     << num(h) << "\" fill=\"none\" stroke=\"black\"/>\n";
  os << "<text x=\"" << num(x0) << "\" y=\"" << num(y0 + h + 16) << "\">x " << general(g.x_min)
     << " m</text>\n";
  os << "<text x=\"" << num(x0 + w) << "\" y=\"" << num(y0 + h + 16) << "\" text-anchor=\"end\">x "
     << general(g.x_max) << " m</text>\n";
  os << "<text x=\"" << num(x0 - 6) << "\" y=\"" << num(y0 + 12) << "\" text-anchor=\"end\">y "
     << general(g.y_max) << "</text>\n";
  os << "<text x=\"" << num(x0 - 6) << "\" y=\"" << num(y0 + h) << "\" text-anchor=\"end\">y "
     << general(g.y_min) << "</text>\n";
  os << "<text x=\"" << num(kWidth / 2) << "\" y=\"" << num(kHeight - 14)
     << "\" text-anchor=\"middle\">occupancy: free 0 (blue), unexplored 0.5 (yellow), occupied 1 "
        "(red)</text>\n";
  os << "</svg>\n";
  return os.str();
}

}  // namespace gleanmer::report
