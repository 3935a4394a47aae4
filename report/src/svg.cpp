#include "gleanmer/report/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gleanmer::report {

namespace {

constexpr double kWidth = 720;
constexpr double kHeight = 420;
constexpr double kLeft = 70;
constexpr double kRight = 20;
constexpr double kTop = 40;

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

// Text with every attribute a reader needs to recompute its box (see svg.h).
struct Label {
  double x = 0, y = 0;
  std::string text;
  double size = 12;
  const char* anchor = "start";
  double rotate = 0;  // degrees about (x, y); negative = counter-clockwise
  std::string fill;
};

void put(std::ostringstream& os, const Label& t, const char* cls) {
  os << "<text class=\"" << cls << "\" x=\"" << num(t.x) << "\" y=\"" << num(t.y)
     << "\" font-size=\"" << general(t.size) << "\" text-anchor=\"" << t.anchor << "\"";
  if (t.rotate != 0)
    os << " transform=\"rotate(" << general(t.rotate) << ' ' << num(t.x) << ' ' << num(t.y)
       << ")\"";
  if (!t.fill.empty()) os << " fill=\"" << t.fill << "\"";
  os << '>' << svgEscape(t.text) << "</text>\n";
}

std::size_t decimalsOf(double step) {
  if (!(step > 0) || step >= 1) return 0;
  return static_cast<std::size_t>(std::ceil(-std::log10(step) - 1e-9));
}

std::string tickText(double v, double step) {
  char buf[64];
  const double r = std::round(v / step) * step;
  std::snprintf(buf, sizeof buf, "%.*f", static_cast<int>(decimalsOf(step)),
                std::abs(r) < step * 1e-9 ? 0.0 : r);
  return buf;
}

double stepOf(const std::vector<double>& ticks) {
  return ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
}

// The plot rectangle and the scales of a chart with a y axis.
struct Frame {
  double width = kWidth, height = kHeight;
  double left = kLeft, top = kTop, plot_w = 0, plot_h = 280;
  std::vector<double> yticks;
  double ylo = 0, yhi = 1;
  double py(double v) const { return top + plot_h * (1 - (v - ylo) / (yhi - ylo)); }
};

double yTickWidth(const std::vector<double>& ticks) {
  double w = 0;
  for (double v : ticks)
    w = std::max(w, estimatedTextWidth(tickText(v, stepOf(ticks)), 12));
  return w;
}

// Left margin: the rotated y label, a gap, the widest tick label, a gap.
double leftMargin(const std::vector<double>& yticks, const std::string& y_label) {
  return 8 + (y_label.empty() ? 0 : 18) + yTickWidth(yticks) + 8;
}

struct LegendEntry {
  std::string name;
  const char* colour;
};

double legendEntryWidth(const LegendEntry& e) {
  return 14 + estimatedTextWidth(e.name, 12) + 16;
}

// Rows of legend entries between the title and the plot, wrapped to the width.
int legendRows(const std::vector<LegendEntry>& entries, double width) {
  if (entries.empty()) return 0;
  int rows = 1;
  double x = 10;
  for (const LegendEntry& e : entries) {
    const double w = legendEntryWidth(e);
    if (x + w > width - 10 && x > 10) ++rows, x = 10;
    x += w;
  }
  return rows;
}

void legend(std::ostringstream& os, const std::vector<LegendEntry>& entries, double width) {
  double x = 10, y = 36;
  for (const LegendEntry& e : entries) {
    const double w = legendEntryWidth(e);
    if (x + w > width - 10 && x > 10) x = 10, y += 18;
    os << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"10\" height=\"10\" fill=\""
       << e.colour << "\"/>\n";
    put(os, {x + 14, y + 9, e.name, 12, "start", 0, ""}, "legend");
    x += w;
  }
}

double titleWidth(const std::string& title) {
  return estimatedTextWidth(title, 15) + 20;
}

void header(std::ostringstream& os, const std::string& title, double width, double height) {
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\""
     << num(height) << "\" viewBox=\"0 0 " << num(width) << ' ' << num(height)
     << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  put(os, {width / 2, 22, title, 15, "middle", 0, ""}, "title");
}

void yAxis(std::ostringstream& os, const Frame& fr, const std::string& label) {
  const double step = stepOf(fr.yticks);
  for (double v : fr.yticks) {
    const double y = fr.py(v);
    os << "<line x1=\"" << num(fr.left) << "\" y1=\"" << num(y) << "\" x2=\""
       << num(fr.left + fr.plot_w) << "\" y2=\"" << num(y) << "\" stroke=\"#dddddd\"/>\n";
    put(os, {fr.left - 8, y + 4, tickText(v, step), 12, "end", 0, ""}, "tick-y");
  }
  const double bottom = fr.top + fr.plot_h;
  os << "<line x1=\"" << num(fr.left) << "\" y1=\"" << num(fr.top) << "\" x2=\"" << num(fr.left)
     << "\" y2=\"" << num(bottom) << "\" stroke=\"black\"/>\n";
  os << "<line x1=\"" << num(fr.left) << "\" y1=\"" << num(bottom) << "\" x2=\""
     << num(fr.left + fr.plot_w) << "\" y2=\"" << num(bottom) << "\" stroke=\"black\"/>\n";
  if (!label.empty())
    put(os, {20, fr.top + fr.plot_h / 2, label, 12, "middle", -90, ""}, "axis-label");
}

// x ticks that fit: the nice step grows until neighbouring labels keep a gap.
std::vector<double> fittingXTicks(double lo, double hi, double plot_w, bool integer) {
  for (int n = 10; n >= 2; --n) {
    std::vector<double> t = niceTicks(lo, hi, n, integer);
    if (t.size() < 2) return t;
    const double step = stepOf(t);
    const double spacing = plot_w / (t.back() - t.front()) * step;
    double widest = 0;
    for (double v : t)
      widest = std::max(widest, estimatedTextWidth(tickText(v, step), 12));
    if (widest + 8 <= spacing) return t;
  }
  return niceTicks(lo, hi, 2, integer);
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

double estimatedTextWidth(const std::string& text, double font_size) {
  double em = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c & 0xc0) == 0x80) continue;  // UTF-8 continuation byte: counted with its lead byte
    if (std::string_view(" .,:;'|!il()[]").find(static_cast<char>(c)) != std::string_view::npos) {
      em += 0.36;
    } else if (c == 'm' || c == 'w' || c == 'M' || c == 'W' || c == '%' || c == '@') {
      em += 0.95;
    } else if (c >= 'A' && c <= 'Z') {
      em += 0.74;
    } else {
      em += 0.64;  // digits and lower case in DejaVu Sans are about 0.55-0.64 em
    }
  }
  return em * font_size;
}

std::vector<double> niceTicks(double lo, double hi, int max_ticks, bool integer) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (lo > hi) std::swap(lo, hi);
  max_ticks = std::max(max_ticks, 2);
  double span = hi - lo;
  if (!(span > 0)) span = std::max(std::abs(lo), 1.0);
  double step = std::pow(10.0, std::floor(std::log10(span / (max_ticks - 1))));
  if (integer) step = std::max(step, 1.0);
  const double mults[] = {1, 2, 5};
  for (int guard = 0; guard < 64; ++guard) {
    bool found = false;
    for (double m : mults) {
      const double s = m * step;
      const double a = std::floor(lo / s + 1e-9), b = std::ceil(hi / s - 1e-9);
      const double n = (b > a ? b - a : 1) + 1;
      if (n <= max_ticks) {
        step = s;
        found = true;
        break;
      }
    }
    if (found) break;
    step *= 10;
  }
  double a = std::floor(lo / step + 1e-9), b = std::ceil(hi / step - 1e-9);
  if (b <= a) {  // one value: a step either side of it, still integers when asked
    a = std::floor(lo / step + 1e-9) - (lo == 0 ? 0 : 1);
    b = a + (lo == 0 ? 1 : 2);
  }
  std::vector<double> t;
  for (double k = a; k <= b + 1e-9; k += 1)
    t.push_back(k * step);
  return t;
}

std::vector<bool> paretoFront(const std::vector<ScatterPoint>& p, bool x_higher_is_better,
                              bool y_higher_is_better) {
  auto ok = [](const ScatterPoint& q) { return std::isfinite(q.x) && std::isfinite(q.y); };
  // In "gain" coordinates higher is better on both axes.
  auto gx = [&](const ScatterPoint& q) { return x_higher_is_better ? q.x : -q.x; };
  auto gy = [&](const ScatterPoint& q) { return y_higher_is_better ? q.y : -q.y; };
  std::vector<bool> front(p.size(), false);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!ok(p[i])) continue;
    bool beaten = false;
    for (std::size_t j = 0; j < p.size() && !beaten; ++j) {
      if (j == i || !ok(p[j])) continue;
      beaten = gx(p[j]) >= gx(p[i]) && gy(p[j]) >= gy(p[i]) &&
               (gx(p[j]) > gx(p[i]) || gy(p[j]) > gy(p[i]));
    }
    front[i] = !beaten;
  }
  return front;
}

std::string barChartSvg(const BarChart& chart) {
  constexpr double kValueSize = 9, kCategorySize = 12;
  const std::size_t n = std::max<std::size_t>(chart.categories.size(), 1);
  const std::size_t m = std::max<std::size_t>(chart.series.size(), 1);
  double max = chart.reference_line;
  for (const BarSeries& s : chart.series)
    for (double v : s.values)
      if (std::isfinite(v)) max = std::max(max, v);
  double widest_category = 0;
  for (const std::string& c : chart.categories)
    widest_category = std::max(widest_category, estimatedTextWidth(c, kCategorySize));

  std::vector<LegendEntry> entries;
  for (std::size_t s = 0; s < chart.series.size(); ++s)
    if (!chart.series[s].name.empty()) entries.push_back({chart.series[s].name, kColours[s % 10]});

  // Width: at least 12 px per bar (room for a vertical value label) and 22 px per group (room for
  // the slanted category labels side by side).
  Frame fr;
  fr.yticks = niceTicks(0, max, 8, false);
  const double min_group = std::max(22.0, 12.0 * static_cast<double>(m) / 0.8);
  fr.width = std::max({kWidth, titleWidth(chart.title)});
  for (int pass = 0; pass < 3; ++pass) {
    fr.left = leftMargin(fr.yticks, chart.y_label);
    fr.width = std::max(fr.width, fr.left + kRight + min_group * static_cast<double>(n));
    fr.plot_w = fr.width - fr.left - kRight;
    const double group_w = fr.plot_w / static_cast<double>(n);
    const bool slanted = widest_category + 6 > group_w;
    if (slanted && !chart.categories.empty()) {
      // A label slanted at 45 degrees ends at its group's centre and reaches left by 0.71 of its
      // width: the first labels must not leave the picture.
      double need = fr.left;
      for (std::size_t c = 0; c < chart.categories.size(); ++c) {
        const double reach =
            0.7072 * (estimatedTextWidth(chart.categories[c], kCategorySize) + kCategorySize) + 6;
        need = std::max(need, reach - group_w * (static_cast<double>(c) + 0.5) + 6);
      }
      if (need > fr.left + 0.5) {
        fr.left = need;
        fr.plot_w = fr.width - fr.left - kRight;
      }
    }
    fr.top = 34 + 18 * legendRows(entries, fr.width) + 12;
    // Head room: every value label must stay inside the plot above its bar.
    const double bar_w = fr.plot_w / static_cast<double>(n) * 0.8 / static_cast<double>(m);
    double need_max = max;
    for (const BarSeries& s : chart.series)
      for (double v : s.values) {
        if (!std::isfinite(v) || v <= 0) continue;
        const std::string t = digits(chart.value_digits, v);
        const double w = estimatedTextWidth(t, kValueSize);
        const double len = w + 1 <= bar_w ? kValueSize + 2 : kValueSize + 1 <= bar_w ? w + 2 : 0;
        if (len > 0) need_max = std::max(need_max, v * fr.plot_h / (fr.plot_h - len - 4));
      }
    fr.yticks = niceTicks(0, need_max, 8, false);
  }
  fr.ylo = fr.yticks.front();
  fr.yhi = fr.yticks.back();
  const double group_w = fr.plot_w / static_cast<double>(n);
  const double bar_w = group_w * 0.8 / static_cast<double>(m);
  const bool slanted = widest_category + 6 > group_w;
  const double label_band =
      slanted ? 0.7072 * (widest_category + kCategorySize) + 16 : kCategorySize + 10;
  fr.height = fr.top + fr.plot_h + label_band + 10;

  // One value-label style for the whole chart: horizontal when every label fits its bar,
  // vertical when every bar is at least a line high, none otherwise (the tooltips and the
  // tables still carry the numbers).
  double widest_value = 0;
  for (const BarSeries& s : chart.series)
    for (double v : s.values)
      if (std::isfinite(v))
        widest_value =
            std::max(widest_value, estimatedTextWidth(digits(chart.value_digits, v), kValueSize));
  const int value_style = widest_value + 1 <= bar_w ? 1 : kValueSize + 1 <= bar_w ? 2 : 0;

  std::ostringstream os;
  header(os, chart.title, fr.width, fr.height);
  legend(os, entries, fr.width);
  yAxis(os, fr, chart.y_label);
  const double bottom = fr.top + fr.plot_h;
  for (std::size_t c = 0; c < chart.categories.size(); ++c) {
    const double gx = fr.left + group_w * static_cast<double>(c);
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      if (c >= chart.series[s].values.size()) continue;
      const double v = chart.series[s].values[c];
      if (!std::isfinite(v)) continue;
      const double h = bottom - fr.py(std::max(v, 0.0));
      const double x = gx + group_w * 0.1 + bar_w * static_cast<double>(s);
      const std::string vt = digits(chart.value_digits, v);
      os << "<rect x=\"" << num(x) << "\" y=\"" << num(bottom - h) << "\" width=\"" << num(bar_w)
         << "\" height=\"" << num(h) << "\" fill=\"" << kColours[s % 10] << "\"><title>"
         << svgEscape(chart.categories[c]) << ": " << svgEscape(vt) << "</title></rect>\n";
      if (value_style == 1) {
        put(os, {x + bar_w / 2, bottom - h - 3, vt, kValueSize, "middle", 0, ""}, "value");
      } else if (value_style == 2) {
        put(os,
            {x + bar_w / 2 + 0.3 * kValueSize, bottom - h - 3, vt, kValueSize, "start", -90, ""},
            "value");
      }
    }
    const double lx = gx + group_w / 2;
    if (slanted) {
      put(os, {lx + 4, bottom + 14, chart.categories[c], kCategorySize, "end", -45, ""},
          "category");
    } else {
      put(os, {lx, bottom + 16, chart.categories[c], kCategorySize, "middle", 0, ""}, "category");
    }
  }
  if (chart.reference_line > 0) {
    const double y = fr.py(chart.reference_line);
    os << "<line x1=\"" << num(fr.left) << "\" y1=\"" << num(y) << "\" x2=\""
       << num(fr.left + fr.plot_w) << "\" y2=\"" << num(y)
       << "\" stroke=\"black\" stroke-dasharray=\"4 3\"/>\n";
  }
  os << "</svg>\n";
  return os.str();
}

std::string lineChartSvg(const LineChart& chart) {
  double xmin = 0, xmax = 0, ymax = 0;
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
  std::vector<LegendEntry> entries;
  for (std::size_t s = 0; s < chart.series.size(); ++s)
    if (!chart.series[s].name.empty()) entries.push_back({chart.series[s].name, kColours[s % 10]});
  Frame fr;
  fr.width = std::max(kWidth, titleWidth(chart.title));
  fr.yticks = niceTicks(0, ymax, 8, false);
  fr.ylo = fr.yticks.front();
  fr.yhi = fr.yticks.back();
  fr.left = leftMargin(fr.yticks, chart.y_label);
  fr.plot_w = fr.width - fr.left - 30;  // room for half of the last x tick label
  fr.top = 34 + 18 * legendRows(entries, fr.width) + 12;
  const std::vector<double> xticks = fittingXTicks(xmin, xmax, fr.plot_w, chart.integer_x);
  const double x0 = xticks.front(), x1 = xticks.back();
  fr.height = fr.top + fr.plot_h + 56;
  auto px = [&](double x) { return fr.left + fr.plot_w * (x - x0) / (x1 - x0); };

  std::ostringstream os;
  header(os, chart.title, fr.width, fr.height);
  legend(os, entries, fr.width);
  yAxis(os, fr, chart.y_label);
  const double bottom = fr.top + fr.plot_h;
  for (double x : xticks) {
    os << "<line x1=\"" << num(px(x)) << "\" y1=\"" << num(bottom) << "\" x2=\"" << num(px(x))
       << "\" y2=\"" << num(bottom + 4) << "\" stroke=\"black\"/>\n";
    put(os, {px(x), bottom + 18, tickText(x, stepOf(xticks)), 12, "middle", 0, ""}, "tick-x");
  }
  if (!chart.x_label.empty())
    put(os, {fr.left + fr.plot_w / 2, bottom + 40, chart.x_label, 12, "middle", 0, ""},
        "axis-label");
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    const LineSeries& ser = chart.series[s];
    os << "<polyline fill=\"none\" stroke=\"" << kColours[s % 10]
       << "\" stroke-width=\"1.5\" points=\"";
    const char* sep = "";
    for (std::size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i) {
      if (!std::isfinite(ser.x[i]) || !std::isfinite(ser.y[i])) continue;
      os << sep << num(px(ser.x[i])) << ',' << num(fr.py(ser.y[i]));
      sep = " ";
    }
    os << "\"/>\n";
  }
  os << "</svg>\n";
  return os.str();
}

namespace {

struct Box {
  double x0, y0, x1, y1;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool inside(const Box& o) const { return x0 >= o.x0 && x1 <= o.x1 && y0 >= o.y0 && y1 <= o.y1; }
};

// The box of an unrotated label: ascent 0.8, descent 0.25 of the size.
Box boxOf(const Label& t) {
  const double w = estimatedTextWidth(t.text, t.size);
  const std::string_view a = t.anchor;
  const double x0 = a == "middle" ? t.x - w / 2 : a == "end" ? t.x - w : t.x;
  return {x0, t.y - 0.8 * t.size, x0 + w, t.y + 0.25 * t.size};
}

}  // namespace

std::string scatterChartSvg(const ScatterChart& chart) {
  constexpr double kPointSize = 11, kR = 4;
  std::vector<std::size_t> shown;
  for (std::size_t i = 0; i < chart.points.size(); ++i)
    if (std::isfinite(chart.points[i].x) && std::isfinite(chart.points[i].y)) shown.push_back(i);
  double xlo = 0, xhi = 1, ylo = 0, yhi = 1;
  if (!shown.empty()) {
    xlo = xhi = chart.points[shown[0]].x;
    ylo = yhi = chart.points[shown[0]].y;
    for (std::size_t i : shown) {
      xlo = std::min(xlo, chart.points[i].x), xhi = std::max(xhi, chart.points[i].x);
      ylo = std::min(ylo, chart.points[i].y), yhi = std::max(yhi, chart.points[i].y);
    }
  }
  // A margin of a tenth of the span around the points, for their labels.
  const double xs = xhi > xlo ? xhi - xlo : std::max(std::abs(xhi), 1.0);
  const double ys = yhi > ylo ? yhi - ylo : std::max(std::abs(yhi), 1.0);
  const std::vector<bool> front =
      paretoFront(chart.points, chart.x_higher_is_better, chart.y_higher_is_better);
  const std::vector<LegendEntry> entries = {{"Pareto front", "#d62728"}, {"dominated", "#7f7f7f"}};
  Frame fr;
  fr.width = std::max(kWidth, titleWidth(chart.title));
  fr.yticks = niceTicks(ylo - 0.12 * ys, yhi + 0.12 * ys, 7, false);
  if (ylo >= 0 && fr.yticks.front() < 0) fr.yticks = niceTicks(0, yhi + 0.12 * ys, 7, false);
  fr.ylo = fr.yticks.front();
  fr.yhi = fr.yticks.back();
  fr.left = leftMargin(fr.yticks, chart.y_label);
  fr.plot_w = fr.width - fr.left - 30;
  fr.top = 34 + 18 * legendRows(entries, fr.width) + 12;
  fr.plot_h = 300;
  std::vector<double> xticks = fittingXTicks(xlo - 0.2 * xs, xhi + 0.2 * xs, fr.plot_w, false);
  if (xlo >= 0 && xticks.front() < 0) xticks = fittingXTicks(0, xhi + 0.2 * xs, fr.plot_w, false);
  const double x0 = xticks.front(), x1 = xticks.back();
  auto px = [&](double x) { return fr.left + fr.plot_w * (x - x0) / (x1 - x0); };
  const double bottom = fr.top + fr.plot_h;

  // Labels: the first free place of eight around the point, else the point's number.
  const Box plot{fr.left + 2, fr.top + 2, fr.left + fr.plot_w - 2, bottom - 2};
  std::vector<Box> taken;
  for (std::size_t i : shown) {
    const double x = px(chart.points[i].x), y = fr.py(chart.points[i].y);
    taken.push_back({x - kR - 1, y - kR - 1, x + kR + 1, y + kR + 1});
  }
  std::vector<Label> labels;
  std::vector<std::size_t> keyed;  // points labelled by their number
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i : shown) {
      const bool numbered = std::find(keyed.begin(), keyed.end(), i) != keyed.end();
      if (pass == 1 && !numbered) continue;
      const std::string text = pass == 0 ? chart.points[i].label : std::to_string(i + 1);
      const double x = px(chart.points[i].x), y = fr.py(chart.points[i].y);
      const Label candidates[] = {
          {x + 7, y + 4, text, kPointSize, "start", 0, ""},
          {x - 7, y + 4, text, kPointSize, "end", 0, ""},
          {x, y - 8, text, kPointSize, "middle", 0, ""},
          {x, y + 17, text, kPointSize, "middle", 0, ""},
          {x + 5, y - 7, text, kPointSize, "start", 0, ""},
          {x + 5, y + 15, text, kPointSize, "start", 0, ""},
          {x - 5, y - 7, text, kPointSize, "end", 0, ""},
          {x - 5, y + 15, text, kPointSize, "end", 0, ""},
          {x, y - 20, text, kPointSize, "middle", 0, ""},
          {x, y + 29, text, kPointSize, "middle", 0, ""},
      };
      bool placed = false;
      for (const Label& cand : candidates) {
        const Box b = boxOf(cand);
        if (!b.inside(plot)) continue;
        if (std::any_of(taken.begin(), taken.end(), [&](const Box& o) { return o.overlaps(b); }))
          continue;
        taken.push_back(b);
        labels.push_back(cand);
        placed = true;
        break;
      }
      if (!placed && pass == 0) keyed.push_back(i);
    }
  }
  fr.height = bottom + 56 + (keyed.empty() ? 0 : 8 + 16 * static_cast<double>(keyed.size()));
  double key_w = 0;
  for (std::size_t i : keyed)
    key_w = std::max(key_w, estimatedTextWidth(std::to_string(i + 1) + ": " + chart.points[i].label,
                                               kPointSize));
  fr.width = std::max(fr.width, fr.left + key_w + 20);

  std::ostringstream os;
  header(os, chart.title, fr.width, fr.height);
  legend(os, entries, fr.width);
  yAxis(os, fr, chart.y_label);
  for (double x : xticks) {
    os << "<line x1=\"" << num(px(x)) << "\" y1=\"" << num(fr.top) << "\" x2=\"" << num(px(x))
       << "\" y2=\"" << num(bottom) << "\" stroke=\"#eeeeee\"/>\n";
    put(os, {px(x), bottom + 18, tickText(x, stepOf(xticks)), 12, "middle", 0, ""}, "tick-x");
  }
  if (!chart.x_label.empty())
    put(os, {fr.left + fr.plot_w / 2, bottom + 40, chart.x_label, 12, "middle", 0, ""},
        "axis-label");
  // The front, joined in x order.
  std::vector<std::size_t> f;
  for (std::size_t i : shown)
    if (front[i]) f.push_back(i);
  std::sort(f.begin(), f.end(), [&](std::size_t a, std::size_t b) {
    return chart.points[a].x < chart.points[b].x ||
           (chart.points[a].x == chart.points[b].x && chart.points[a].y < chart.points[b].y);
  });
  if (f.size() > 1) {
    os << "<polyline class=\"pareto\" fill=\"none\" stroke=\"#d62728\" stroke-dasharray=\"5 3\" "
          "points=\"";
    const char* sep = "";
    for (std::size_t i : f) {
      os << sep << num(px(chart.points[i].x)) << ',' << num(fr.py(chart.points[i].y));
      sep = " ";
    }
    os << "\"/>\n";
  }
  for (std::size_t i : shown) {
    const ScatterPoint& p = chart.points[i];
    os << "<circle class=\"" << (front[i] ? "pareto" : "dominated") << "\" cx=\"" << num(px(p.x))
       << "\" cy=\"" << num(fr.py(p.y)) << "\" r=\"" << general(kR) << "\" fill=\""
       << (front[i] ? "#d62728" : "white") << "\" stroke=\"" << (front[i] ? "#d62728" : "#7f7f7f")
       << "\" stroke-width=\"1.5\"><title>" << svgEscape(p.label) << ": "
       << svgEscape(digits(4, p.x)) << ", " << svgEscape(digits(4, p.y)) << "</title></circle>\n";
  }
  for (const Label& l : labels)
    put(os, l, "point-label");
  double ky = bottom + 64;
  for (std::size_t i : keyed) {
    put(os,
        {fr.left, ky, std::to_string(i + 1) + ": " + chart.points[i].label, kPointSize, "start", 0,
         ""},
        "point-key");
    ky += 16;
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
    os << "<line x1=\"" << num(x) << "\" y1=\"" << num(kTopT) << "\" x2=\"" << num(x) << "\" y2=\""
       << num(plot_bottom) << "\" stroke=\"#dddddd\"/>\n";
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
    os << "<rect x=\"" << num(lx) << "\" y=\"32\" width=\"10\" height=\"10\" fill=\"" << colours[i]
       << "\"/>\n";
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
         << svgEscape(r.label + " " + names[k] + ": " + digits(3, values[k]))
         << "</title></rect>\n";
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
  header(os, g.title, kWidth, kHeight);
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
  // The extent in metres, to the centimetre.
  auto metres = [](const char* axis, double v) { return std::string(axis) + " " + num(v) + " m"; };
  put(os, {x0, y0 + h + 16, metres("x", g.x_min), 12, "start", 0, ""}, "tick-x");
  put(os, {x0 + w, y0 + h + 16, metres("x", g.x_max), 12, "end", 0, ""}, "tick-x");
  put(os, {x0 - 6, y0 + 12, metres("y", g.y_max), 12, "end", 0, ""}, "tick-y");
  put(os, {x0 - 6, y0 + h, metres("y", g.y_min), 12, "end", 0, ""}, "tick-y");
  put(os,
      {kWidth / 2, kHeight - 14,
       "occupancy: free 0 (blue), unexplored 0.5 (yellow), occupied 1 (red)", 12, "middle", 0, ""},
      "axis-label");
  os << "</svg>\n";
  return os.str();
}

}  // namespace gleanmer::report
