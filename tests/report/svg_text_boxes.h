#pragma once
// Reading a chart's texts back from its SVG (the attributes every <text> of gleanmer::report's
// charts carries) and checking them: no text without a class, none outside the viewBox, no two
// overlapping, by the library's own width estimate (estimatedTextWidth). Header-only, for the
// tests of the library and of the plots the reports draw with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gleanmer/report/svg.h"

namespace gleanmer::report::svg_check {

struct Text {
  std::string cls, text, anchor;
  double x = 0, y = 0, size = 12, rotate = 0;
  std::array<double, 8> corners{};  // x0 y0 x1 y1 x2 y2 x3 y3 after rotation
};

inline std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t a = tag.find(key);
  if (a == std::string::npos) return "";
  const std::size_t b = tag.find('"', a + key.size());
  return tag.substr(a + key.size(), b - a - key.size());
}

inline std::string unescape(std::string s) {
  const std::pair<const char*, const char*> entities[] = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}};
  for (const auto& [from, to] : entities)
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + 1))
      s.replace(p, std::string(from).size(), to);
  return s;
}

inline std::vector<Text> texts(const std::string& svg) {
  std::vector<Text> out;
  for (std::size_t p = svg.find("<text "); p != std::string::npos; p = svg.find("<text ", p + 1)) {
    const std::size_t close = svg.find('>', p);
    const std::size_t end = svg.find("</text>", close);
    const std::string tag = svg.substr(p, close - p);
    Text t;
    t.cls = attribute(tag, "class");
    t.text = unescape(svg.substr(close + 1, end - close - 1));
    t.anchor = attribute(tag, "text-anchor");
    t.x = std::stod(attribute(tag, "x"));
    t.y = std::stod(attribute(tag, "y"));
    t.size = std::stod(attribute(tag, "font-size"));
    const std::string tr = attribute(tag, "transform");
    if (!tr.empty()) t.rotate = std::stod(tr.substr(tr.find('(') + 1));
    const double w = estimatedTextWidth(t.text, t.size);
    const double x0 = t.anchor == "middle" ? t.x - w / 2 : t.anchor == "end" ? t.x - w : t.x;
    const double xs[4] = {x0, x0 + w, x0 + w, x0};
    const double ys[4] = {t.y - 0.8 * t.size, t.y - 0.8 * t.size, t.y + 0.25 * t.size,
                          t.y + 0.25 * t.size};
    const double a = t.rotate * M_PI / 180, c = std::cos(a), s = std::sin(a);
    for (int i = 0; i < 4; ++i) {
      t.corners[2 * i] = t.x + (xs[i] - t.x) * c - (ys[i] - t.y) * s;
      t.corners[2 * i + 1] = t.y + (xs[i] - t.x) * s + (ys[i] - t.y) * c;
    }
    out.push_back(t);
  }
  return out;
}

// Separating axes of two convex quadrilaterals; touching (within half a pixel) is not overlap.
inline bool overlap(const Text& a, const Text& b) {
  for (const Text* q : {&a, &b}) {
    for (int e = 0; e < 2; ++e) {
      const double ex = q->corners[2 * (e + 1)] - q->corners[2 * e];
      const double ey = q->corners[2 * (e + 1) + 1] - q->corners[2 * e + 1];
      const double len = std::hypot(ex, ey);
      const double nx = -ey / len, ny = ex / len;
      double amin = 1e18, amax = -1e18, bmin = 1e18, bmax = -1e18;
      for (int i = 0; i < 4; ++i) {
        const double pa = a.corners[2 * i] * nx + a.corners[2 * i + 1] * ny;
        const double pb = b.corners[2 * i] * nx + b.corners[2 * i + 1] * ny;
        amin = std::min(amin, pa), amax = std::max(amax, pa);
        bmin = std::min(bmin, pb), bmax = std::max(bmax, pb);
      }
      if (amax <= bmin + 0.5 || bmax <= amin + 0.5) return false;
    }
  }
  return true;
}

inline double viewBox(const std::string& svg, int which) {
  const std::string vb = attribute(svg.substr(0, svg.find('>')), "viewBox");
  double v[4] = {0, 0, 0, 0};
  std::sscanf(vb.c_str(), "%lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3]);
  return v[which];
}

// What makes the picture hard to read: texts without a class, leaving the viewBox, overlapping.
inline std::vector<std::string> problems(const std::string& svg) {
  std::vector<std::string> out;
  const std::vector<Text> t = texts(svg);
  const double w = viewBox(svg, 2), h = viewBox(svg, 3);
  for (const Text& x : t) {
    if (x.cls.empty()) out.push_back("'" + x.text + "' has no class");
    for (int i = 0; i < 4; ++i) {
      const double cx = x.corners[2 * i], cy = x.corners[2 * i + 1];
      if (cx < -0.01 || cx > w + 0.01 || cy < -0.01 || cy > h + 0.01) {
        out.push_back("'" + x.text + "' leaves the picture");
        break;
      }
    }
  }
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t j = i + 1; j < t.size(); ++j)
      if (overlap(t[i], t[j]))
        out.push_back("'" + t[i].text + "' (" + t[i].cls + ") overlaps '" + t[j].text + "' (" +
                      t[j].cls + ")");
  return out;
}

inline void expectReadable(const std::string& svg) {
  ASSERT_FALSE(texts(svg).empty());
  EXPECT_EQ(problems(svg), std::vector<std::string>{});
}

inline std::vector<std::string> ofClass(const std::string& svg, const std::string& cls) {
  std::vector<std::string> out;
  for (const Text& t : texts(svg))
    if (t.cls == cls) out.push_back(t.text);
  return out;
}

}  // namespace gleanmer::report::svg_check
