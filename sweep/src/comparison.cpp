#include "gleanmer/sweep/comparison.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "gleanmer/power/report_writer.h"
#include "gleanmer/report/html.h"
#include "gleanmer/report/svg.h"

namespace gleanmer::sweep {

const std::vector<Metric>& headlineMetrics() {
  static const std::vector<Metric> m = {
      {"fps", "construction throughput", "fps", "/throughput/fps", 1, true},
      {"construction_mw", "construction power", "mW", "/power/construction/average_mw", 1, false},
      {"energy_per_frame_uj", "construction energy per frame", "µJ",
       "/throughput/energy_per_frame_uj", 1, false},
      {"cps", "query throughput", "cps", "/throughput/cps", 1, true},
      {"query_mw", "query power", "mW", "/power/query/average_mw", 1, false},
      {"energy_per_query_nj", "query energy per coordinate", "nJ",
       "/throughput/energy_per_query_nj", 1, false},
      {"cache_hit_rate_construction", "cache hit rate, construction", "%",
       "/caches/construction/hit_rate", 100, true},
      {"cache_hit_rate_query", "cache hit rate, query", "%", "/caches/query/hit_rate", 100, true},
      {"bus_utilisation_construction", "bus utilisation, construction", "%",
       "/bus/construction/utilisation", 100, false},
      {"map_kb", "map size in the buffer", "KB", "/map/buffer_bytes", 1.0 / 1024, false},
      {"map_metric_kb", "map size, 88 B + 40 B metric", "KB", "/map/metric_bytes", 1.0 / 1024,
       false},
      {"gaussians_occupied", "occupied Gaussians", "", "/map/gaussians_occupied", 1, false},
      {"gaussians_free", "free Gaussians", "", "/map/gaussians_free", 1, false},
      {"auc", "ROC-AUC (ray labels)", "", "/accuracy/auc_ray", 1, true},
      {"accelerator_mm2", "accelerator area", "mm²", "/area/accelerator_mm2", 1, false},
      {"area_mm2", "chip area estimate", "mm²", "/area/total_mm2", 1, false},
      {"logic_gates", "logic gates (NAND2 equivalents)", "M", "/area/logic_gates", 1e-6, false},
      {"sram_kb", "on-chip SRAM", "KB", "/area/sram_kb", 1, false},
      {"wall_seconds", "host wall time", "s", "/host/wall_seconds", 1, false, true},
  };
  return m;
}

std::vector<Metric> selectMetrics(const std::vector<std::string>& keys) {
  if (keys.empty()) {
    std::vector<Metric> model;
    for (const Metric& m : headlineMetrics())
      if (!m.host) model.push_back(m);
    return model;
  }
  std::vector<Metric> out;
  for (const std::string& k : keys) {
    const auto& all = headlineMetrics();
    auto it = std::find_if(all.begin(), all.end(), [&](const Metric& m) { return m.key == k; });
    if (it == all.end()) {
      std::string known;
      for (const Metric& m : all)
        known += (known.empty() ? "" : ", ") + m.key;
      throw SweepError("unknown metric '" + k + "' (known: " + known + ")");
    }
    out.push_back(*it);
  }
  return out;
}

std::optional<double> metricValue(const nlohmann::json& report, const Metric& m) {
  const nlohmann::json::json_pointer ptr(m.pointer);
  if (!report.contains(ptr)) return std::nullopt;
  const auto& v = report.at(ptr);
  if (!v.is_number()) return std::nullopt;
  return m.scale * v.get<double>();
}

std::optional<double> Comparison::ratio(std::size_t m, std::size_t c) const {
  const auto& v = values.at(m);
  if (!v.at(c) || !v.at(baseline) || *v.at(baseline) == 0) return std::nullopt;
  return *v.at(c) / *v.at(baseline);
}

std::optional<double> Comparison::rangeRatio(const RatioRange& range, std::size_t column) const {
  for (std::size_t m = 0; m < metrics.size(); ++m)
    if (metrics[m].key == range.metric) return ratio(m, column);
  return std::nullopt;
}

namespace {

void flatten(const nlohmann::json& j, const std::string& prefix,
             std::map<std::string, std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items())
      flatten(v, prefix.empty() ? k : prefix + "." + k, out);
    return;
  }
  out[prefix] = j.is_string() ? j.get<std::string>() : j.dump();
}

}  // namespace

std::vector<std::vector<Setting>> differingSettings(
    const std::vector<std::optional<nlohmann::json>>& reports) {
  std::vector<std::map<std::string, std::string>> flat(reports.size());
  std::vector<bool> has(reports.size(), false);
  std::set<std::string> keys;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    if (!reports[i] || !reports[i]->contains("config")) continue;
    has[i] = true;
    flatten(reports[i]->at("config"), "", flat[i]);
    for (const auto& [k, v] : flat[i])
      keys.insert(k);
  }
  std::vector<std::vector<Setting>> out(reports.size());
  for (const std::string& k : keys) {
    // Differences among the reports that have a configuration (a failed run has none).
    std::set<std::string> values;
    for (std::size_t i = 0; i < flat.size(); ++i) {
      if (!has[i]) continue;
      const auto it = flat[i].find(k);
      values.insert(it == flat[i].end() ? std::string("(absent)") : it->second);
    }
    if (values.size() < 2) continue;
    for (std::size_t i = 0; i < flat.size(); ++i) {
      const auto it = flat[i].find(k);
      out[i].push_back({k, it == flat[i].end() ? std::string("(absent)") : it->second});
    }
  }
  return out;
}

std::vector<RatioRange> parseRatioRanges(const nlohmann::json& paper) {
  std::vector<RatioRange> out;
  if (!paper.is_object() || !paper.contains("ratio_range") || paper["ratio_range"].is_null())
    return out;
  const nlohmann::json& r = paper["ratio_range"];
  if (!r.is_object()) throw SweepError("paper.ratio_range: expected {metric: [low, high]}");
  for (const auto& [key, range] : r.items()) {
    (void)selectMetrics({key});  // throws for an unknown metric key
    if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number() ||
        range[0].get<double>() > range[1].get<double>()) {
      throw SweepError("paper.ratio_range." + key + ": expected [low, high] with low <= high");
    }
    out.push_back({key, range[0].get<double>(), range[1].get<double>()});
  }
  return out;
}

Comparison compareReports(const std::string& title, const std::vector<std::string>& names,
                          const std::vector<std::optional<nlohmann::json>>& reports,
                          const std::vector<std::string>& errors, std::size_t baseline,
                          const std::vector<Metric>& metrics) {
  if (reports.empty()) throw SweepError("nothing to compare");
  if (names.size() != reports.size() || errors.size() != reports.size()) {
    throw SweepError("compareReports: names, reports and errors differ in length");
  }
  if (baseline >= reports.size()) {
    throw SweepError("baseline " + std::to_string(baseline) + " is out of range (" +
                     std::to_string(reports.size()) + " reports)");
  }
  Comparison c;
  c.title = title;
  c.names = names;
  c.errors = errors;
  c.settings.resize(names.size());
  c.baseline = baseline;
  c.metrics = metrics;
  for (const Metric& m : metrics) {
    std::vector<std::optional<double>> row;
    for (const auto& r : reports)
      row.push_back(r ? metricValue(*r, m) : std::nullopt);
    c.values.push_back(row);
  }
  return c;
}

Comparison compareSweep(const std::string& title, const std::vector<PointResult>& results,
                        std::size_t baseline, const std::vector<Metric>& metrics) {
  std::vector<std::string> names, errors;
  std::vector<std::optional<nlohmann::json>> reports;
  for (const PointResult& r : results) {
    names.push_back(r.point.name);
    errors.push_back(r.error);
    reports.push_back(r.report);
  }
  Comparison c = compareReports(title, names, reports, errors, baseline, metrics);
  for (std::size_t i = 0; i < results.size(); ++i)
    c.settings[i] = results[i].point.settings;
  return c;
}

namespace {

std::string g(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string settingsText(const std::vector<Setting>& s) {
  std::string t;
  for (const Setting& x : s)
    t += (t.empty() ? "" : ", ") + x.key + "=" + x.value;
  return t;
}

}  // namespace

std::vector<std::string> columnLabels(const Comparison& c) {
  // Each key by its shortest dotted suffix that no other key of the comparison shares.
  // Keys that have one value in every column (a --zip partner held fixed) tell no column apart:
  // left out, unless no key differs.
  std::map<std::string, std::set<std::string>> values;
  for (const auto& settings : c.settings)
    for (const Setting& s : settings)
      values[s.key].insert(s.value);
  std::set<std::string> keys;
  for (const auto& [k, v] : values)
    if (v.size() > 1) keys.insert(k);
  if (keys.empty())
    for (const auto& [k, v] : values)
      keys.insert(k);
  std::map<std::string, std::string> short_key;
  for (const std::string& k : keys) {
    std::size_t at = k.size();
    for (;;) {
      at = at == 0 ? std::string::npos : k.rfind('.', at - 1);
      const std::string suffix = at == std::string::npos ? k : k.substr(at + 1);
      const bool unique = std::none_of(keys.begin(), keys.end(), [&](const std::string& o) {
        return o != k &&
               (o == suffix || (o.size() > suffix.size() &&
                                o.compare(o.size() - suffix.size(), suffix.size(), suffix) == 0 &&
                                o[o.size() - suffix.size() - 1] == '.'));
      });
      if (unique || at == std::string::npos) {
        short_key[k] = suffix;
        break;
      }
    }
  }
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < c.names.size(); ++i) {
    std::string t;
    if (i < c.settings.size())
      for (const Setting& s : c.settings[i])
        if (keys.count(s.key)) t += (t.empty() ? "" : ", ") + short_key[s.key] + "=" + s.value;
    labels.push_back(t.empty() ? c.names[i] : t);
  }
  return labels;
}

std::string comparisonMarkdown(const Comparison& c) {
  std::ostringstream md;
  md << "# " << c.title << (c.partial.empty() ? "" : " (PARTIAL)") << "\n\n";
  if (!c.partial.empty()) md << "**Partial result:** " << c.partial << ".\n\n";
  if (!c.paper_claim.empty()) md << "Paper: " << c.paper_claim << ".\n\n";
  if (!c.paper_ranges.empty()) {
    md << "| paper's range |";
    for (std::size_t i = 0; i < c.names.size(); ++i)
      if (i != c.baseline) md << " " << i << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < c.names.size(); ++i)
      if (i != c.baseline) md << "---|";
    md << "\n";
    for (const RatioRange& r : c.paper_ranges) {
      md << "| " << r.metric << " " << g(r.low) << "-" << g(r.high) << "x |";
      for (std::size_t i = 0; i < c.names.size(); ++i) {
        if (i == c.baseline) continue;
        const std::optional<double> x = c.rangeRatio(r, i);
        if (!x) {
          md << " - |";
          continue;
        }
        const bool inside = *x >= r.low && *x <= r.high;
        md << " " << g(*x) << "x " << (inside ? "inside" : "**outside**") << " |";
      }
      md << "\n";
    }
    md << "\n";
  }
  md << "Baseline: **" << c.names[c.baseline] << "**. Cells: value (ratio to the baseline).\n\n";
  md << "| # | run | settings | status |\n|---|---|---|---|\n";
  for (std::size_t i = 0; i < c.names.size(); ++i) {
    md << "| " << i << " | " << c.names[i] << (i == c.baseline ? " (baseline)" : "") << " | "
       << settingsText(c.settings[i]) << " | " << (c.errors[i].empty() ? "ok" : c.errors[i])
       << " |\n";
  }
  md << "\n| metric |";
  for (std::size_t i = 0; i < c.names.size(); ++i)
    md << " " << i << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < c.names.size(); ++i)
    md << "---|";
  md << "\n";
  for (std::size_t m = 0; m < c.metrics.size(); ++m) {
    const Metric& me = c.metrics[m];
    md << "| " << me.label << (me.unit.empty() ? "" : " (" + me.unit + ")") << " |";
    for (std::size_t i = 0; i < c.names.size(); ++i) {
      const auto& v = c.values[m][i];
      md << " " << (v ? g(*v) : "-");
      if (i != c.baseline) {
        const auto r = c.ratio(m, i);
        if (r) md << " (" << g(*r) << "x)";
      }
      md << " |";
    }
    md << "\n";
  }
  return md.str();
}

nlohmann::ordered_json comparisonJson(const Comparison& c) {
  nlohmann::ordered_json j;
  j["comparison_format"] = "gleanmer-comparison/1";
  j["title"] = c.title;
  j["paper_claim"] = c.paper_claim;
  nlohmann::ordered_json ranges = nlohmann::ordered_json::array();
  for (const RatioRange& r : c.paper_ranges) {
    nlohmann::ordered_json per = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < c.names.size(); ++i) {
      if (i == c.baseline) continue;
      const std::optional<double> x = c.rangeRatio(r, i);
      per.push_back({{"column", i},
                     {"ratio", x ? nlohmann::ordered_json(*x) : nlohmann::ordered_json()},
                     {"inside", x ? nlohmann::ordered_json(*x >= r.low && *x <= r.high)
                                  : nlohmann::ordered_json()}});
    }
    ranges.push_back({{"metric", r.metric}, {"low", r.low}, {"high", r.high}, {"runs", per}});
  }
  j["paper_ranges"] = ranges;
  j["baseline"] = c.baseline;
  if (!c.partial.empty()) j["partial"] = c.partial;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < c.names.size(); ++i) {
    nlohmann::ordered_json settings = nlohmann::ordered_json::object();
    for (const Setting& s : c.settings[i])
      settings[s.key] = s.value;
    runs.push_back({{"name", c.names[i]},
                    {"settings", settings},
                    {"ok", c.errors[i].empty()},
                    {"error", c.errors[i]}});
  }
  j["runs"] = runs;
  nlohmann::ordered_json metrics = nlohmann::ordered_json::array();
  for (std::size_t m = 0; m < c.metrics.size(); ++m) {
    nlohmann::ordered_json values = nlohmann::ordered_json::array();
    nlohmann::ordered_json ratios = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < c.names.size(); ++i) {
      const auto& v = c.values[m][i];
      values.push_back(v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr));
      const auto r = c.ratio(m, i);
      ratios.push_back(r ? nlohmann::ordered_json(*r) : nlohmann::ordered_json(nullptr));
    }
    metrics.push_back({{"key", c.metrics[m].key},
                       {"label", c.metrics[m].label},
                       {"unit", c.metrics[m].unit},
                       {"values", values},
                       {"ratios", ratios}});
  }
  j["metrics"] = metrics;
  return j;
}

std::string comparisonSvg(const Comparison& c) {
  report::BarChart chart;
  const std::vector<std::string> labels = columnLabels(c);
  chart.title =
      c.title + (c.partial.empty() ? "" : " (PARTIAL)") + ": ratio to " + labels[c.baseline];
  chart.y_label = "ratio to baseline";
  chart.reference_line = 1;
  std::vector<std::size_t> shown;
  for (std::size_t m = 0; m < c.metrics.size(); ++m) {
    bool any = false;
    for (std::size_t i = 0; i < c.names.size(); ++i)
      any = any || c.ratio(m, i).has_value();
    if (any) shown.push_back(m);
  }
  for (std::size_t m : shown)
    chart.categories.push_back(c.metrics[m].key);
  for (std::size_t i = 0; i < c.names.size(); ++i) {
    report::BarSeries s;
    s.name = labels[i];
    for (std::size_t m : shown) {
      const auto r = c.ratio(m, i);
      s.values.push_back(r ? *r : std::numeric_limits<double>::quiet_NaN());
    }
    chart.series.push_back(s);
  }
  return report::barChartSvg(chart);
}

namespace {

std::optional<std::size_t> metricIndex(const Comparison& c, const std::string& key) {
  for (std::size_t m = 0; m < c.metrics.size(); ++m) {
    if (c.metrics[m].key != key) continue;
    for (const auto& v : c.values[m])
      if (v) return m;
  }
  return std::nullopt;
}

}  // namespace

std::string paretoSvg(const Comparison& c) {
  // Construction first (the paper's headline figure), then the query phase.
  const std::pair<const char*, std::vector<const char*>> axes[] = {
      {"fps", {"energy_per_frame_uj", "construction_mw"}},
      {"cps", {"energy_per_query_nj", "query_mw"}}};
  for (const auto& [x_key, y_keys] : axes) {
    const auto xm = metricIndex(c, x_key);
    if (!xm) continue;
    for (const char* y_key : y_keys) {
      const auto ym = metricIndex(c, y_key);
      if (!ym) continue;
      const Metric& X = c.metrics[*xm];
      const Metric& Y = c.metrics[*ym];
      report::ScatterChart chart;
      chart.title = c.title + (c.partial.empty() ? "" : " (PARTIAL)") + ": " + Y.label +
                    " against " + X.label;
      chart.x_label = X.label + (X.unit.empty() ? "" : " (" + X.unit + ")");
      chart.y_label = Y.label + (Y.unit.empty() ? "" : " (" + Y.unit + ")");
      chart.x_higher_is_better = X.higher_is_better;
      chart.y_higher_is_better = Y.higher_is_better;
      const std::vector<std::string> labels = columnLabels(c);
      for (std::size_t i = 0; i < c.names.size(); ++i) {
        const auto& x = c.values[*xm][i];
        const auto& y = c.values[*ym][i];
        chart.points.push_back({labels[i], x ? *x : std::numeric_limits<double>::quiet_NaN(),
                                y ? *y : std::numeric_limits<double>::quiet_NaN()});
      }
      return report::scatterChartSvg(chart);
    }
  }
  return std::string();
}

std::string comparisonHtml(const Comparison& c) {
  std::string body = report::markdownToHtml(comparisonMarkdown(c), nullptr);
  body += "<h2>Plots</h2>\n";
  body +=
      report::figure(comparisonSvg(c), "each metric as a ratio to the baseline (dashed line at 1)");
  const std::string pareto = paretoSvg(c);
  if (!pareto.empty())
    body += report::figure(pareto, "energy against throughput; filled points: the Pareto front");
  return report::htmlPage(c.title + (c.partial.empty() ? "" : " (PARTIAL)"), body);
}

std::vector<std::filesystem::path> writeComparison(const Comparison& c,
                                                   const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  std::vector<std::filesystem::path> files;
  auto put = [&](const char* name, const std::string& text) {
    power::writeTextFile(dir / name, text);
    files.push_back(dir / name);
  };
  put("comparison.md", comparisonMarkdown(c));
  put("comparison.json", comparisonJson(c).dump(2) + "\n");
  put("comparison.svg", comparisonSvg(c));
  if (const std::string pareto = paretoSvg(c); !pareto.empty()) put("pareto.svg", pareto);
  put("comparison.html", comparisonHtml(c));
  return files;
}

}  // namespace gleanmer::sweep
