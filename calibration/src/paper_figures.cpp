#include "gleanmer/calibration/paper_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>

#include "gleanmer/config/json_reader.h"

#ifndef GLEANMER_PAPER_FIGURES_FILE
#define GLEANMER_PAPER_FIGURES_FILE "calibration/paper_figures.json"
#endif
#ifndef GLEANMER_INSTALLED_FIGURES_FROM_BIN
#define GLEANMER_INSTALLED_FIGURES_FROM_BIN "../share/gleanmer-vp/calibration/paper_figures.json"
#endif

namespace gleanmer::calibration {

std::string RunSpec::name() const {
  return scene + "__" + sweep::SweepPlan::pointName(settings);
}

bool RunSpec::operator<(const RunSpec& o) const {
  if (scene != o.scene) return scene < o.scene;
  return std::lexicographical_compare(settings.begin(), settings.end(), o.settings.begin(),
                                      o.settings.end(),
                                      [](const sweep::Setting& a, const sweep::Setting& b) {
                                        return a.key != b.key ? a.key < b.key : a.value < b.value;
                                      });
}

namespace {

std::vector<sweep::Setting> sorted(std::vector<sweep::Setting> s) {
  std::sort(s.begin(), s.end(),
            [](const sweep::Setting& a, const sweep::Setting& b) { return a.key < b.key; });
  return s;
}

std::string settingValue(const nlohmann::json& v, const std::string& file, const std::string& key) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number() || v.is_boolean()) return v.dump();
  throw InputError(file, key, "expected a string, number or boolean");
}

std::vector<sweep::Setting> settingsOf(const nlohmann::json& j, const std::string& file,
                                       const std::string& key) {
  if (!j.is_object()) throw InputError(file, key, "expected an object {key: value}");
  std::vector<sweep::Setting> out;
  for (const auto& [k, v] : j.items())
    out.push_back({k, settingValue(v, file, key + "." + k)});
  return sorted(std::move(out));
}

std::string text(const nlohmann::json& j, const char* name, const std::string& file,
                 const std::string& key, bool required) {
  if (!j.contains(name)) {
    if (required) throw InputError(file, key + "." + name, "missing");
    return "";
  }
  if (!j.at(name).is_string()) throw InputError(file, key + "." + name, "expected a string");
  return j.at(name).get<std::string>();
}

}  // namespace

std::vector<RunSpec> PaperFigure::runs() const {
  std::vector<RunSpec> r{{scene, set}};
  if (ratio) r.push_back({scene, over});
  return r;
}

std::string PaperFigure::paperText() const {
  const std::string u = unit.empty() ? "" : " " + unit;
  if (paper_min == paper_max) return formatNumber(paper_min) + u;
  return formatNumber(paper_min) + "–" + formatNumber(paper_max) + u;
}

PaperFigures PaperFigures::load(const std::filesystem::path& path) {
  const std::string file = path.string();
  nlohmann::json j;
  try {
    j = config::readJsonFile(path, "paper figures file");
  } catch (const config::JsonInputError& e) {
    throw InputError(e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != "gleanmer-paper-figures/1") {
    throw InputError(file, "format", "expected \"gleanmer-paper-figures/1\"");
  }
  if (!j.contains("figures") || !j["figures"].is_array()) {
    throw InputError(file, "figures", "expected an array");
  }
  PaperFigures out;
  out.path = file;
  std::set<std::string> ids;
  const auto& metrics = sweep::headlineMetrics();
  for (std::size_t i = 0; i < j["figures"].size(); ++i) {
    const nlohmann::json& f = j["figures"][i];
    std::string key = "figures[" + std::to_string(i) + "]";
    if (!f.is_object()) throw InputError(file, key, "expected an object");
    PaperFigure fig;
    fig.id = text(f, "id", file, key, true);
    key = "figures." + fig.id;
    if (!ids.insert(fig.id).second) throw InputError(file, key, "id given twice");
    fig.scene = text(f, "scene", file, key, true);
    if (fig.scene.empty()) throw InputError(file, key + ".scene", "empty");
    const std::string kind = f.contains("kind") ? text(f, "kind", file, key, true) : "metric";
    if (kind != "metric" && kind != "ratio") {
      throw InputError(file, key + ".kind", "expected \"metric\" or \"ratio\"");
    }
    fig.ratio = kind == "ratio";
    const std::string metric = text(f, "metric", file, key, true);
    auto m = std::find_if(metrics.begin(), metrics.end(),
                          [&](const sweep::Metric& x) { return x.key == metric; });
    if (m == metrics.end() || m->host) {
      throw InputError(file, key + ".metric", "unknown metric '" + metric + "'");
    }
    fig.metric = *m;
    if (f.contains("set")) fig.set = settingsOf(f["set"], file, key + ".set");
    if (fig.ratio) {
      if (!f.contains("over")) throw InputError(file, key + ".over", "missing (a ratio needs it)");
      fig.over = settingsOf(f["over"], file, key + ".over");
      if (fig.over == fig.set) throw InputError(file, key + ".over", "the same run as set");
    } else if (f.contains("over")) {
      throw InputError(file, key + ".over", "only a ratio has it");
    }
    const bool has_value = f.contains("value");
    const bool has_range = f.contains("range");
    if (has_value == has_range) throw InputError(file, key, "give exactly one of value and range");
    if (has_value) {
      if (!f["value"].is_number()) throw InputError(file, key + ".value", "expected a number");
      fig.paper_min = fig.paper_max = f["value"].get<double>();
    } else {
      const auto& r = f["range"];
      if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() ||
          r[0].get<double>() > r[1].get<double>()) {
        throw InputError(file, key + ".range", "expected [low, high] with low <= high");
      }
      fig.paper_min = r[0].get<double>();
      fig.paper_max = r[1].get<double>();
    }
    if (!(fig.paper_min > 0)) {
      throw InputError(file, key, "the paper's value must be positive (errors are log ratios)");
    }
    fig.unit = text(f, "unit", file, key, false);
    fig.source = text(f, "source", file, key, true);
    fig.description = text(f, "description", file, key, false);
    out.figures.push_back(std::move(fig));
  }
  return out;
}

const PaperFigure* PaperFigures::find(const std::string& id) const {
  for (const PaperFigure& f : figures)
    if (f.id == id) return &f;
  return nullptr;
}

std::filesystem::path defaultPaperFiguresFile() {
  if (const char* env = std::getenv("GLEANMER_PAPER_FIGURES"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path() / GLEANMER_INSTALLED_FIGURES_FROM_BIN;
    if (std::filesystem::is_regular_file(installed, ec)) return installed.lexically_normal();
  }
  return GLEANMER_PAPER_FIGURES_FILE;
}

std::optional<double> figureValue(const PaperFigure& figure,
                                  const std::map<RunSpec, const nlohmann::json*>& reports,
                                  std::string& error) {
  std::vector<double> v;
  for (const RunSpec& r : figure.runs()) {
    auto it = reports.find(r);
    if (it == reports.end() || it->second == nullptr) {
      error = "run " + r.name() + " failed";
      return std::nullopt;
    }
    const auto x = sweep::metricValue(*it->second, figure.metric);
    if (!x) {
      error = "run " + r.name() + " has no " + figure.metric.pointer;
      return std::nullopt;
    }
    v.push_back(*x);
  }
  if (!figure.ratio) return v[0];
  if (v[1] == 0) {
    error = "run " + figure.runs()[1].name() + ": " + figure.metric.key + " is 0";
    return std::nullopt;
  }
  return v[0] / v[1];
}

double logError(double model, double lo, double hi) {
  if (!(model > 0)) return std::numeric_limits<double>::infinity();
  if (model < lo) return std::log(model / lo);
  if (model > hi) return std::log(model / hi);
  return 0;
}

double percentError(double model, double lo, double hi) {
  if (model < lo) return 100 * (model / lo - 1);
  if (model > hi) return 100 * (model / hi - 1);
  return 0;
}

std::string formatNumber(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  const double a = std::fabs(v);
  if (a != 0 && (a >= 1e6 || a < 1e-3)) {
    std::snprintf(buf, sizeof buf, "%.4g", v);
  } else if (a >= 1000) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.4g", v);
  }
  return buf;
}

}  // namespace gleanmer::calibration
