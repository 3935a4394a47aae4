#include "gleanmer/sensitivity/sensitivity.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "gleanmer/power/report_writer.h"
#include "gleanmer/report/svg.h"

namespace gleanmer::sensitivity {

using config::ParamSpec;
using config::ParamType;
using sweep::Metric;
using sweep::PointResult;
using sweep::Setting;
using sweep::SweepPoint;

namespace {

// Shortest text that reads back as the same double ("0.15", "1e+06"): the --set value of a
// float point and every number the outputs print in full.
std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string boundText(double v) { return std::isfinite(v) ? shortest(v) : (v < 0 ? "-inf" : "inf"); }

std::string valueText(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string percentText(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.2f %%", v);
  return buf;
}

const char* directionName(Direction d) { return d == Direction::kDown ? "-50 %" : "+100 %"; }
const char* directionKey(Direction d) { return d == Direction::kDown ? "down" : "up"; }
constexpr Direction kDirections[] = {Direction::kDown, Direction::kUp};

bool isPowerOfTwo(double v) {
  if (!(v >= 1) || v != std::floor(v)) return false;
  const auto u = static_cast<std::uint64_t>(v);
  return (u & (u - 1)) == 0;
}

bool numeric(const ParamSpec& spec) {
  return spec.type == ParamType::kInt || spec.type == ParamType::kFloat;
}

const char* typeName(ParamType t) {
  switch (t) {
    case ParamType::kInt:
      return "int";
    case ParamType::kFloat:
      return "float";
    case ParamType::kBool:
      return "bool";
    case ParamType::kString:
      return "string";
  }
  return "?";
}

nlohmann::ordered_json numberOrNull(std::optional<double> v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}

std::string failureText(const PointResult& r) {
  if (r.exit_code < 0) return "failed: " + r.error;
  if (!r.report) return "failed: exit code " + std::to_string(r.exit_code) + ", no report.json";
  return "failed: exit code " + std::to_string(r.exit_code);
}

std::string mdEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out;
}

}  // namespace

Move planMove(const ParamSpec& spec, double base, Direction direction) {
  if (!numeric(spec)) {
    throw SensitivityError("'" + spec.key + "' is a " + typeName(spec.type) +
                           " parameter: only numeric keys can be moved by a percentage");
  }
  Move m;
  m.direction = direction;
  m.requested = base * (direction == Direction::kDown ? kDownFactor : kUpFactor);
  const bool integer = spec.type == ParamType::kInt;
  double v = m.requested;
  if (integer) {
    v = std::round(v);
    // At least one step from the default, in the direction the factor moves it (0 has none:
    // down is -1, up +1).
    if (v == base) {
      const double away = m.requested - base;
      v = base + (away < 0 ? -1 : away > 0 ? 1 : (direction == Direction::kDown ? -1 : 1));
    }
  } else if (base == 0) {
    m.note = "the default is 0, which a relative move does not change";
    return m;
  }
  if (v < spec.min) {
    v = spec.min;
    m.clamped = true;
    m.note = "clamped to the valid minimum " + boundText(spec.min);
  } else if (v > spec.max) {
    v = spec.max;
    m.clamped = true;
    m.note = "clamped to the valid maximum " + boundText(spec.max);
  }
  if (v == base) {
    m.note = std::string("the default is the valid ") + (v == spec.min ? "minimum " : "maximum ") +
             boundText(v);
    m.clamped = false;
    return m;
  }
  if (integer && spec.power_of_two && !isPowerOfTwo(v)) {
    m.note = "the value must be a power of two and " + shortest(v) + " is not";
    m.clamped = false;
    return m;
  }
  m.possible = true;
  m.value = v;
  m.text = integer ? std::to_string(static_cast<std::int64_t>(v)) : shortest(v);
  return m;
}

Parameter planParameter(const ParamSpec& spec, const nlohmann::json& base) {
  if (!numeric(spec) || !base.is_number()) {
    throw SensitivityError("'" + spec.key + "' is a " + typeName(spec.type) +
                           " parameter: only numeric keys can be moved by a percentage");
  }
  Parameter p;
  p.key = spec.key;
  p.unit = spec.unit;
  p.integer = spec.type == ParamType::kInt;
  p.base = base.get<double>();
  p.base_text = p.integer ? std::to_string(base.get<std::int64_t>()) : shortest(p.base);
  p.valid_min = spec.min;
  p.valid_max = spec.max;
  p.has_plausible = spec.hasPlausibleRange();
  if (p.has_plausible) {
    p.plausible_min = spec.plausible_min;
    p.plausible_max = spec.plausible_max;
  }
  p.down = planMove(spec, p.base, Direction::kDown);
  p.up = planMove(spec, p.base, Direction::kUp);
  return p;
}

std::vector<std::string> plausibleKeys(const config::ParamRegistry& registry) {
  std::vector<std::string> keys;
  for (const auto& [key, spec] : registry.all())
    if (spec.hasPlausibleRange()) keys.push_back(key);
  return keys;
}

std::vector<Metric> sensitivityFigures() {
  return sweep::selectMetrics({"fps", "cps", "construction_mw", "query_mw", "accelerator_mm2"});
}

SensitivityPlan makePlan(const config::ParamRegistry& registry, std::vector<std::string> keys,
                         const std::vector<std::string>& sets, const std::string& scenario,
                         int frames) {
  SensitivityPlan plan;
  plan.scenario = scenario;
  plan.frames = frames;
  config::Config config(registry);
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw SensitivityError("--set '" + s + "': expected key=value");
    }
    try {
      config.set(s);
    } catch (const config::ConfigError& e) {
      throw SensitivityError(e.what());
    }
    const Setting setting{s.substr(0, eq), s.substr(eq + 1)};
    auto it = std::find_if(plan.fixed.begin(), plan.fixed.end(),
                           [&](const Setting& f) { return f.key == setting.key; });
    if (it != plan.fixed.end()) {
      it->value = setting.value;  // the last one wins, as in a run
    } else {
      plan.fixed.push_back(setting);
    }
  }
  if (keys.empty()) {
    keys = plausibleKeys(registry);
    if (keys.empty()) {
      throw SensitivityError(
          "no parameter declares a plausible range: name the keys to move with --keys K1,K2");
    }
  }
  std::set<std::string> seen;
  for (const std::string& key : keys) {
    const ParamSpec* spec = registry.find(key);
    if (!spec) throw SensitivityError("unknown key '" + key + "' (see --print-config)");
    if (!seen.insert(key).second) throw SensitivityError("key '" + key + "' is given twice");
    plan.parameters.push_back(planParameter(*spec, config.valueOf(key)));
  }
  plan.points.push_back({0, plan.fixed, "default"});
  for (const Parameter& p : plan.parameters) {
    for (Direction d : kDirections) {
      const Move& m = p.move(d);
      std::size_t index = 0;
      if (m.possible) {
        std::vector<Setting> settings = plan.fixed;
        auto it = std::find_if(settings.begin(), settings.end(),
                               [&](const Setting& f) { return f.key == p.key; });
        if (it != settings.end()) {
          it->value = m.text;
        } else {
          settings.push_back({p.key, m.text});
        }
        index = plan.points.size();
        plan.points.push_back(
            {index, std::move(settings), sweep::SweepPlan::pointName({{p.key, m.text}})});
      }
      (d == Direction::kDown ? plan.down_point : plan.up_point).push_back(index);
    }
  }
  return plan;
}

std::optional<double> SensitivityResult::changePercent(std::size_t parameter, Direction d,
                                                       std::size_t f) const {
  const PointOutcome& o = outcome(parameter, d);
  if (!base.ok || !o.ok || !base.values[f] || !o.values[f]) return std::nullopt;
  const double b = *base.values[f];
  if (b == 0) return std::nullopt;
  return (*o.values[f] - b) / std::abs(b) * 100.0;
}

std::vector<std::size_t> SensitivityResult::ranking(std::size_t f) const {
  const std::size_t n = plan.parameters.size();
  std::vector<double> magnitude(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (Direction d : kDirections)
      if (const auto c = changePercent(i, d, f)) magnitude[i] = std::max(magnitude[i], std::abs(*c));
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i)
    order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (magnitude[a] != magnitude[b]) return magnitude[a] > magnitude[b];
    return plan.parameters[a].key < plan.parameters[b].key;
  });
  return order;
}

std::size_t SensitivityResult::failedPoints() const {
  std::size_t n = base.ran && !base.ok ? 1 : 0;
  for (const auto* list : {&down, &up})
    for (const PointOutcome& o : *list)
      n += o.ran && !o.ok ? 1 : 0;
  return n;
}

SensitivityResult collectResult(SensitivityPlan plan, const std::vector<PointResult>& results) {
  SensitivityResult r;
  r.figures = sensitivityFigures();
  std::map<std::size_t, const PointResult*> by_index;
  for (const PointResult& p : results)
    by_index[p.point.index] = &p;
  const auto outcomeOf = [&](std::size_t index) {
    PointOutcome o;
    o.values.assign(r.figures.size(), std::nullopt);
    const auto it = by_index.find(index);
    if (it == by_index.end()) {
      o.ran = false;
      o.status = "failed: not run";
      return o;
    }
    const PointResult& p = *it->second;
    o.ran = true;
    o.ok = p.ok();
    o.status = o.ok ? "ok" : failureText(p);
    if (o.ok && p.report) {
      for (std::size_t f = 0; f < r.figures.size(); ++f)
        o.values[f] = sweep::metricValue(*p.report, r.figures[f]);
    }
    return o;
  };
  r.base = outcomeOf(0);
  for (std::size_t i = 0; i < plan.parameters.size(); ++i) {
    for (Direction d : kDirections) {
      const Move& m = plan.parameters[i].move(d);
      PointOutcome o;
      if (m.possible) {
        o = outcomeOf(plan.pointOf(i, d));
      } else {
        o.values.assign(r.figures.size(), std::nullopt);
        o.status = "impossible: " + m.note;
      }
      (d == Direction::kDown ? r.down : r.up).push_back(std::move(o));
    }
  }
  r.plan = std::move(plan);
  return r;
}

namespace {

std::string title(const SensitivityPlan& p) {
  std::string t = "Sensitivity on " + (p.scenario.empty() ? std::string("the runs' input") : p.scenario);
  if (p.frames >= 0) t += ", " + std::to_string(p.frames) + " frames";
  return t;
}

std::string figureName(const Metric& m) {
  return m.label + (m.unit.empty() ? "" : " (" + m.unit + ")");
}

std::string moveCell(const Move& m) {
  if (!m.possible) return "impossible: " + m.note;
  return m.text + (m.clamped ? " (" + m.note + ")" : "");
}

std::string rangeText(double lo, double hi) {
  return "[" + boundText(lo) + ", " + boundText(hi) + "]";
}

}  // namespace

std::string sensitivityMarkdown(const SensitivityResult& r) {
  const SensitivityPlan& plan = r.plan;
  std::ostringstream os;
  os << "# " << title(plan) << "\n\n";
  os << "One parameter at a time moved to -50 % and +100 % of its default (integers rounded and at "
        "least 1 away from the default, clamped to the valid range); every point is one run, and "
        "each change is relative to the default point. "
     << plan.points.size() << " points, " << r.failedPoints() << " failed.\n\n";
  if (!plan.fixed.empty()) {
    os << "Every point runs with";
    for (const Setting& s : plan.fixed)
      os << " `--set " << mdEscape(s.key + "=" + s.value) << "`";
    os << ".\n\n";
  }
  os << "## Parameters\n\n";
  os << "| parameter | default | -50 % | +100 % | valid range | plausible range |\n";
  os << "|---|---|---|---|---|---|\n";
  for (const Parameter& p : plan.parameters) {
    os << "| `" << p.key << "` | " << p.base_text << (p.unit.empty() ? "" : " " + p.unit) << " | "
       << mdEscape(moveCell(p.down)) << " | " << mdEscape(moveCell(p.up)) << " | "
       << rangeText(p.valid_min, p.valid_max) << " | "
       << (p.has_plausible ? rangeText(p.plausible_min, p.plausible_max) : "") << " |\n";
  }
  os << "\n## Default point\n\n";
  if (!r.base.ok) {
    os << "**The default point " << mdEscape(r.base.status)
       << "**: no change can be computed.\n\n";
  }
  os << "| figure | value |\n|---|---|\n";
  for (std::size_t f = 0; f < r.figures.size(); ++f) {
    os << "| " << figureName(r.figures[f]) << " | "
       << (r.base.values[f] ? valueText(*r.base.values[f])
                            : (r.base.ok ? "n/a" : mdEscape(r.base.status)))
       << " |\n";
  }
  for (std::size_t f = 0; f < r.figures.size(); ++f) {
    const Metric& m = r.figures[f];
    os << "\n## " << figureName(m) << "\n\n";
    os << "Largest change of either move first.\n\n";
    os << "| parameter | -50 % | " << m.key << " | change | +100 % | " << m.key
       << " | change |\n";
    os << "|---|---|---|---|---|---|---|\n";
    for (std::size_t i : r.ranking(f)) {
      const Parameter& p = plan.parameters[i];
      os << "| `" << p.key << "` |";
      for (Direction d : kDirections) {
        const Move& mv = p.move(d);
        const PointOutcome& o = r.outcome(i, d);
        if (!mv.possible) {
          os << " " << mdEscape(o.status) << " | | |";
          continue;
        }
        os << " " << mv.text << " | ";
        if (!o.ok) {
          os << mdEscape(o.status) << " | |";
          continue;
        }
        const auto c = r.changePercent(i, d, f);
        os << (o.values[f] ? valueText(*o.values[f]) : "n/a") << " | "
           << (c ? percentText(*c) : "") << " |";
      }
      os << "\n";
    }
  }
  return os.str();
}

nlohmann::ordered_json sensitivityJson(const SensitivityResult& r) {
  const SensitivityPlan& plan = r.plan;
  nlohmann::ordered_json j;
  j["sensitivity_format"] = "gleanmer-sensitivity/1";
  j["scenario"] = plan.scenario;
  j["frames"] = plan.frames >= 0 ? nlohmann::ordered_json(plan.frames) : nullptr;
  nlohmann::ordered_json fixed = nlohmann::ordered_json::object();
  for (const Setting& s : plan.fixed)
    fixed[s.key] = s.value;
  j["settings"] = fixed;
  j["factors"] = {{"down", kDownFactor}, {"up", kUpFactor}};
  nlohmann::ordered_json figures = nlohmann::ordered_json::array();
  for (const Metric& m : r.figures)
    figures.push_back({{"key", m.key}, {"label", m.label}, {"unit", m.unit}});
  j["figures"] = figures;
  const auto valuesJson = [&](const PointOutcome& o) {
    nlohmann::ordered_json v = nlohmann::ordered_json::object();
    for (std::size_t f = 0; f < r.figures.size(); ++f)
      v[r.figures[f].key] = numberOrNull(o.values[f]);
    return v;
  };
  j["default"] = {{"point", "default"},
                  {"ok", r.base.ok},
                  {"status", r.base.status},
                  {"values", valuesJson(r.base)}};
  nlohmann::ordered_json params = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < plan.parameters.size(); ++i) {
    const Parameter& p = plan.parameters[i];
    nlohmann::ordered_json pj;
    pj["key"] = p.key;
    pj["unit"] = p.unit;
    pj["type"] = p.integer ? "int" : "float";
    const auto number = [&](double v) {
      return p.integer ? nlohmann::ordered_json(static_cast<std::int64_t>(v))
                       : nlohmann::ordered_json(v);
    };
    pj["default"] = number(p.base);
    pj["valid_min"] = numberOrNull(p.valid_min);
    pj["valid_max"] = numberOrNull(p.valid_max);
    pj["plausible_min"] = p.has_plausible ? nlohmann::ordered_json(p.plausible_min) : nullptr;
    pj["plausible_max"] = p.has_plausible ? nlohmann::ordered_json(p.plausible_max) : nullptr;
    for (Direction d : kDirections) {
      const Move& m = p.move(d);
      const PointOutcome& o = r.outcome(i, d);
      nlohmann::ordered_json mj;
      mj["requested"] = m.requested;
      mj["possible"] = m.possible;
      mj["value"] = m.possible ? number(m.value) : nullptr;
      mj["clamped"] = m.clamped;
      mj["note"] = m.note;
      mj["point"] = m.possible ? plan.points[plan.pointOf(i, d)].name : "";
      mj["ok"] = o.ok;
      mj["status"] = o.status;
      mj["values"] = valuesJson(o);
      nlohmann::ordered_json change = nlohmann::ordered_json::object();
      for (std::size_t f = 0; f < r.figures.size(); ++f)
        change[r.figures[f].key] = numberOrNull(r.changePercent(i, d, f));
      mj["change_percent"] = change;
      pj[directionKey(d)] = mj;
    }
    params.push_back(pj);
  }
  j["parameters"] = params;
  nlohmann::ordered_json ranking = nlohmann::ordered_json::object();
  for (std::size_t f = 0; f < r.figures.size(); ++f) {
    nlohmann::ordered_json keys = nlohmann::ordered_json::array();
    for (std::size_t i : r.ranking(f))
      keys.push_back(plan.parameters[i].key);
    ranking[r.figures[f].key] = keys;
  }
  j["ranking"] = ranking;
  j["failed_points"] = r.failedPoints();
  return j;
}

std::string tornadoSvg(const SensitivityResult& r, std::size_t figure) {
  const Metric& m = r.figures.at(figure);
  report::TornadoChart chart;
  chart.title = figureName(m) + ": " + title(r.plan);
  chart.x_label = "change of " + m.key + " against the default point (%)";
  chart.low_name = directionName(Direction::kDown);
  chart.high_name = directionName(Direction::kUp);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i : r.ranking(figure)) {
    report::TornadoRow row;
    row.label = r.plan.parameters[i].key;
    for (Direction d : kDirections) {
      const PointOutcome& o = r.outcome(i, d);
      const auto c = r.changePercent(i, d, figure);
      const std::string note = !o.ran ? (o.status.rfind("impossible", 0) == 0 ? "impossible" : o.status)
                               : !o.ok ? "failed"
                               : !r.base.ok ? "default point failed"
                                            : "n/a";
      (d == Direction::kDown ? row.low : row.high) = c ? *c : nan;
      (d == Direction::kDown ? row.low_note : row.high_note) = c ? "" : note;
    }
    chart.rows.push_back(row);
  }
  return report::tornadoChartSvg(chart);
}

std::vector<std::filesystem::path> writeSensitivity(const SensitivityResult& r,
                                                    const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> paths{dir / "sensitivity.md", dir / "sensitivity.json"};
  power::writeTextFile(paths[0], sensitivityMarkdown(r));
  power::writeTextFile(paths[1], sensitivityJson(r).dump(2) + "\n");
  for (std::size_t f = 0; f < r.figures.size(); ++f) {
    paths.push_back(dir / ("tornado_" + r.figures[f].key + ".svg"));
    power::writeTextFile(paths.back(), tornadoSvg(r, f));
  }
  return paths;
}

}  // namespace gleanmer::sensitivity
