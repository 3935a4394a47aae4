#include "gleanmer/calibration/calibration.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include "gleanmer/config/json_reader.h"
#include "gleanmer/output_file/output_file.h"

namespace gleanmer::calibration {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

nlohmann::json readSpec(const std::filesystem::path& path) {
  try {
    return config::readJsonFile(path, "calibration spec");
  } catch (const config::JsonInputError& e) {
    throw InputError(e.what());
  }
}

double clampTo(const FitParameter& p, double v) {
  v = std::clamp(v, p.min, p.max);
  return p.integer ? std::round(v) : v;
}

// `value` must be one the key's declaration accepts (type, range, choices).
void checkValue(const config::ParamRegistry& registry, const std::string& key,
                const nlohmann::json& value, const std::string& file, const std::string& where) {
  config::Config check(registry);
  try {
    check.setValue(key, value, file);
  } catch (const config::ConfigError& e) {
    throw InputError(file, where, e.what());
  }
}

void writeText(const std::filesystem::path& file, const std::string& text) {
  output_file::OutputFile::writeFile(file.string(), text);
}

}  // namespace

std::string parameterText(const FitParameter& p, double value) {
  if (p.integer || (!p.values.empty() && value == std::round(value))) {
    return std::to_string(std::llround(value));
  }
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

CalibrationSpec CalibrationSpec::load(const std::filesystem::path& path,
                                      const config::ParamRegistry& registry) {
  const std::string file = path.string();
  const nlohmann::json j = readSpec(path);
  if (!j.is_object() || !j.contains("format") || j["format"] != "gleanmer-calibration-spec/1") {
    throw InputError(file, "format", "expected \"gleanmer-calibration-spec/1\"");
  }
  static const std::set<std::string> known = {"format",    "description", "parameters", "targets",
                                              "structure", "frames",      "max_points", "figures"};
  for (const auto& [k, v] : j.items())
    if (!known.count(k)) throw InputError(file, k, "unknown key");
  CalibrationSpec s;
  s.path = file;
  if (!j.contains("parameters") || !j["parameters"].is_array() || j["parameters"].empty()) {
    throw InputError(file, "parameters", "expected a non-empty array of configuration keys");
  }
  const auto& params = j["parameters"];
  if (params.size() > kMaxParameters) {
    throw InputError(file, "parameters",
                     std::to_string(params.size()) + " parameters: at most " +
                         std::to_string(kMaxParameters) + " may be fitted");
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string where = "parameters[" + std::to_string(i) + "]";
    const nlohmann::json& e = params[i];
    std::string key;
    std::optional<double> start;
    if (e.is_string()) {
      key = e.get<std::string>();
    } else if (e.is_object() && e.contains("key") && e["key"].is_string()) {
      key = e["key"].get<std::string>();
      for (const auto& [k, v] : e.items()) {
        if (k == "key" || k == "values") continue;
        if (k != "start") throw InputError(file, where + "." + k, "unknown key");
        if (!v.is_number()) throw InputError(file, where + ".start", "expected a number");
        start = v.get<double>();
      }
    } else {
      throw InputError(file, where, "expected a key or {\"key\": K, \"start\": V}");
    }
    const config::ParamSpec* p = registry.find(key);
    if (p == nullptr) throw InputError(file, where, "unknown configuration key '" + key + "'");
    if (p->type != config::ParamType::kInt && p->type != config::ParamType::kFloat) {
      throw InputError(file, where, "'" + key + "' is not numeric");
    }
    if (!p->hasPlausibleRange()) {
      throw InputError(file, where,
                       "'" + key +
                           "' has no declared plausible range (only structural "
                           "parameters with one can be fitted)");
    }
    for (const FitParameter& q : s.parameters)
      if (q.key == key) throw InputError(file, where, "'" + key + "' given twice");
    FitParameter fp;
    fp.key = key;
    fp.min = p->plausible_min;
    fp.max = p->plausible_max;
    fp.integer = p->type == config::ParamType::kInt;
    fp.reason = p->plausible_reason;
    if (e.is_object() && e.contains("values")) {
      const nlohmann::json& vs = e["values"];
      if (!vs.is_array() || vs.size() < 2) {
        throw InputError(file, where + ".values", "expected an array of at least two numbers");
      }
      for (std::size_t k = 0; k < vs.size(); ++k) {
        const std::string w = where + ".values[" + std::to_string(k) + "]";
        if (!vs[k].is_number()) throw InputError(file, w, "expected a number");
        const double v = vs[k].get<double>();
        if (v < fp.min || v > fp.max) {
          throw InputError(file, w, "outside the plausible range of '" + key + "'");
        }
        if (!fp.values.empty() && v <= fp.values.back()) {
          throw InputError(file, w, "the values must be in ascending order");
        }
        checkValue(registry, key, vs[k], file, w);
        fp.values.push_back(v);
      }
      // The search runs over the indices.
      const double want = start                          ? *start
                          : p->default_value.is_number() ? p->default_value.get<double>()
                                                         : fp.min;
      std::size_t at = 0;
      for (std::size_t k = 1; k < fp.values.size(); ++k)
        if (std::abs(fp.values[k] - want) < std::abs(fp.values[at] - want)) at = k;
      if (start && fp.values[at] != *start) {
        throw InputError(file, where + ".start", "not one of the values");
      }
      fp.min = 0;
      fp.max = static_cast<double>(fp.values.size() - 1);
      fp.integer = true;
      fp.start = static_cast<double>(at);
    } else if (start) {
      if (*start < fp.min || *start > fp.max || (fp.integer && *start != std::round(*start))) {
        throw InputError(file, where + ".start", "outside the plausible range of '" + key + "'");
      }
      fp.start = *start;
    } else {
      fp.start =
          clampTo(fp, p->default_value.is_number() ? p->default_value.get<double>() : fp.min);
    }
    s.parameters.push_back(fp);
  }
  if (!j.contains("targets") || !j["targets"].is_array() || j["targets"].empty()) {
    throw InputError(file, "targets", "expected a non-empty array of figure ids");
  }
  for (std::size_t i = 0; i < j["targets"].size(); ++i) {
    const std::string where = "targets[" + std::to_string(i) + "]";
    const nlohmann::json& e = j["targets"][i];
    FitTarget t;
    if (e.is_string()) {
      t.figure = e.get<std::string>();
    } else if (e.is_object() && e.contains("figure") && e["figure"].is_string()) {
      t.figure = e["figure"].get<std::string>();
      for (const auto& [k, v] : e.items()) {
        if (k == "figure") continue;
        if (k != "weight") throw InputError(file, where + "." + k, "unknown key");
        if (!v.is_number() || !(v.get<double>() > 0)) {
          throw InputError(file, where + ".weight", "expected a positive number");
        }
        t.weight = v.get<double>();
      }
    } else {
      throw InputError(file, where, "expected a figure id or {\"figure\": ID, \"weight\": W}");
    }
    for (const FitTarget& u : s.targets)
      if (u.figure == t.figure) throw InputError(file, where, "'" + t.figure + "' given twice");
    s.targets.push_back(t);
  }
  if (j.contains("structure")) {
    if (!j["structure"].is_object()) {
      throw InputError(file, "structure", "expected an object of configuration key: value");
    }
    for (const auto& [key, v] : j["structure"].items()) {
      const std::string where = "structure." + key;
      for (const FitParameter& q : s.parameters)
        if (q.key == key) throw InputError(file, where, "'" + key + "' is also fitted");
      checkValue(registry, key, v, file, where);
      s.structure.push_back({key, v.is_string() ? v.get<std::string>() : v.dump()});
      s.structure_values[key] = v;
    }
  }
  if (j.contains("frames")) {
    if (!j["frames"].is_number_integer() || j["frames"].get<int>() < 1) {
      throw InputError(file, "frames", "expected an integer >= 1");
    }
    s.frames = j["frames"].get<int>();
  }
  if (j.contains("max_points")) {
    if (!j["max_points"].is_number_integer() || j["max_points"].get<int>() < 1) {
      throw InputError(file, "max_points", "expected an integer >= 1");
    }
    s.max_points = j["max_points"].get<std::size_t>();
  }
  if (j.contains("figures")) {
    if (!j["figures"].is_string()) throw InputError(file, "figures", "expected a file name");
    std::filesystem::path f = j["figures"].get<std::string>();
    if (f.is_relative()) f = path.parent_path() / f;  // relative to the spec
    s.figures_file = f.string();
  }
  return s;
}

void CalibrationSpec::check(const PaperFigures& figures) const {
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const std::string where = "targets[" + std::to_string(i) + "]";
    const PaperFigure* f = figures.find(targets[i].figure);
    if (f == nullptr) {
      throw InputError(
          path, where,
          "unknown figure id '" + targets[i].figure + "' (not in " + figures.path + ")");
    }
    if (f->scene != kCalibrationScene) {
      throw InputError(path, where,
                       "'" + f->id + "' is a " + f->scene +
                           " figure: the calibration fits Room figures only (the others are "
                           "predictions)");
    }
    for (const RunSpec& r : f->runs()) {
      for (const sweep::Setting& s : r.settings) {
        for (const FitParameter& p : parameters) {
          if (p.key == s.key) {
            throw InputError(path, where, "'" + f->id + "' sets " + s.key + ", a fitted parameter");
          }
        }
        for (const sweep::Setting& fixed : structure) {
          if (fixed.key == s.key) {
            throw InputError(path, where,
                             "'" + f->id + "' sets " + s.key + ", which the structure holds fixed");
          }
        }
      }
    }
  }
}

namespace {

struct Evaluation {
  double objective = kInf;
  std::vector<TargetResult> targets;
};

std::vector<sweep::Setting> pointSettings(const CalibrationSpec& spec,
                                          const std::vector<double>& x) {
  std::vector<sweep::Setting> s = spec.structure;
  for (std::size_t i = 0; i < x.size(); ++i)
    s.push_back({spec.parameters[i].key,
                 parameterText(spec.parameters[i], spec.parameters[i].valueAt(x[i]))});
  return s;
}

}  // namespace

CalibrationResult fit(const CalibrationSpec& spec, const PaperFigures& figures, RunCache& runs,
                      std::ostream& log) {
  const std::size_t n = spec.parameters.size();
  std::vector<const PaperFigure*> targets;
  std::vector<RunSpec> needed;
  for (const FitTarget& t : spec.targets) {
    targets.push_back(figures.find(t.figure));
    for (const RunSpec& r : targets.back()->runs())
      if (std::find(needed.begin(), needed.end(), r) == needed.end()) needed.push_back(r);
  }
  CalibrationResult result;
  std::map<std::vector<double>, Evaluation> memo;

  // Evaluates the points not seen yet, all their runs in one parallel batch.
  auto evaluate = [&](const std::vector<std::vector<double>>& points) {
    std::vector<std::vector<double>> fresh;
    for (const auto& x : points)
      if (!memo.count(x) && std::find(fresh.begin(), fresh.end(), x) == fresh.end())
        fresh.push_back(x);
    if (fresh.empty()) return;
    std::vector<RunRequest> requests;
    for (const auto& x : fresh) {
      const auto settings = pointSettings(spec, x);
      const std::string point = "points/" + sweep::SweepPlan::pointName(settings);
      for (const RunSpec& r : needed)
        requests.push_back({point, settings, r});
    }
    const std::vector<RunOutcome> outcomes = runs.run(requests, log);
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      std::map<RunSpec, const nlohmann::json*> reports;
      for (std::size_t r = 0; r < needed.size(); ++r) {
        const RunOutcome& o = outcomes[k * needed.size() + r];
        reports[needed[r]] = o.report ? &*o.report : nullptr;
        if (!o.error.empty()) {
          result.failures.push_back(o.dir.string() + ": " + o.error);
        }
      }
      Evaluation e;
      e.objective = 0;
      for (std::size_t t = 0; t < targets.size(); ++t) {
        TargetResult tr;
        tr.figure = targets[t];
        tr.weight = spec.targets[t].weight;
        tr.model = figureValue(*targets[t], reports, tr.error);
        if (tr.model) {
          tr.residual = logError(*tr.model, targets[t]->paper_min, targets[t]->paper_max);
          e.objective += tr.weight * tr.residual * tr.residual;
        } else {
          e.objective = kInf;
        }
        e.targets.push_back(tr);
      }
      if (!std::isfinite(e.objective)) e.objective = kInf;
      std::string text;
      for (const auto& s : pointSettings(spec, fresh[k]))
        text += (text.empty() ? "" : ", ") + s.key + "=" + s.value;
      log << "point " << memo.size() + 1 << ": " << text << ": objective "
          << (std::isfinite(e.objective) ? formatNumber(e.objective) : "failed") << '\n';
      memo[fresh[k]] = std::move(e);
    }
  };

  std::vector<double> x(n), step(n);
  for (std::size_t i = 0; i < n; ++i) {
    const FitParameter& p = spec.parameters[i];
    x[i] = clampTo(p, p.start);
    step[i] = p.integer ? std::max(1.0, std::round((p.max - p.min) / 4)) : (p.max - p.min) / 4;
  }
  evaluate({x});
  if (!std::isfinite(memo.at(x).objective)) {
    log << "the starting point has no objective (see the failed runs)\n";
  }
  auto converged = [&](std::size_t i) {
    const FitParameter& p = spec.parameters[i];
    return p.integer ? step[i] < 1 : step[i] < 1e-3 * (p.max - p.min) || p.max == p.min;
  };
  while (memo.size() < spec.max_points && memo.at(x).objective > 0) {
    std::vector<std::vector<double>> candidates;
    for (std::size_t i = 0; i < n; ++i) {
      if (converged(i)) continue;
      for (double sign : {1.0, -1.0}) {
        std::vector<double> y = x;
        y[i] = clampTo(spec.parameters[i], x[i] + sign * step[i]);
        if (y[i] != x[i]) candidates.push_back(y);
      }
    }
    bool all_converged = true;
    for (std::size_t i = 0; i < n; ++i)
      all_converged = all_converged && converged(i);
    if (all_converged) break;
    evaluate(candidates);
    const std::vector<double>* best = nullptr;
    for (const auto& y : candidates)  // ties: the first candidate, so the search is deterministic
      if (memo.at(y).objective < (best ? memo.at(*best).objective : memo.at(x).objective))
        best = &y;
    if (best != nullptr) {
      x = *best;
    } else {
      for (std::size_t i = 0; i < n; ++i)
        step[i] = spec.parameters[i].integer ? std::floor(step[i] / 2) : step[i] / 2;
    }
  }

  const Evaluation& e = memo.at(x);
  result.values = x;
  for (std::size_t i = 0; i < n; ++i) {
    const FitParameter& p = spec.parameters[i];
    const double eps = 1e-9 * std::max(1.0, p.max - p.min);
    result.at_min.push_back(x[i] <= p.min + eps);
    result.at_max.push_back(x[i] >= p.max - eps);
  }
  result.objective = e.objective;
  result.targets = e.targets;
  result.points = memo.size();
  result.runs_executed = runs.executed();
  result.runs_cached = runs.cached();
  result.runs_failed = runs.failed();
  return result;
}

nlohmann::ordered_json calibrationJson(const CalibrationSpec& spec, const PaperFigures& figures,
                                       const CalibrationResult& r) {
  nlohmann::ordered_json j;
  j["calibration_format"] = "gleanmer-calibration/1";
  j["spec"] = spec.path;
  j["figures"] = figures.path;
  j["scene"] = kCalibrationScene;
  j["frames"] = spec.frames;
  j["structure"] = spec.structure_values;
  j["objective"] = std::isfinite(r.objective) ? nlohmann::ordered_json(r.objective)
                                              : nlohmann::ordered_json(nullptr);
  nlohmann::ordered_json params = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const FitParameter& p = spec.parameters[i];
    nlohmann::ordered_json q;
    q["key"] = p.key;
    const double value = p.valueAt(r.values[i]);
    if (p.integer && p.values.empty()) {
      q["value"] = std::llround(value);
    } else {
      q["value"] = value;
    }
    q["start"] = p.valueAt(p.start);
    q["plausible_min"] = p.rangeMin();
    q["plausible_max"] = p.rangeMax();
    if (!p.values.empty()) q["values"] = p.values;
    q["plausible_reason"] = p.reason;
    q["integer"] = p.integer;
    q["model_gap"] = r.at_min[i] || r.at_max[i];
    q["at_end"] = r.at_min[i] ? "min" : r.at_max[i] ? "max" : "";
    params.push_back(q);
  }
  j["parameters"] = params;
  nlohmann::ordered_json targets = nlohmann::ordered_json::array();
  for (const TargetResult& t : r.targets) {
    nlohmann::ordered_json q;
    q["figure"] = t.figure->id;
    q["description"] = t.figure->description;
    q["source"] = t.figure->source;
    q["weight"] = t.weight;
    q["model"] = t.model ? nlohmann::ordered_json(*t.model) : nlohmann::ordered_json(nullptr);
    q["paper_min"] = t.figure->paper_min;
    q["paper_max"] = t.figure->paper_max;
    q["unit"] = t.figure->unit;
    q["residual"] = t.model ? nlohmann::ordered_json(t.residual) : nlohmann::ordered_json(nullptr);
    q["error_percent"] = t.model ? nlohmann::ordered_json(percentError(
                                       *t.model, t.figure->paper_min, t.figure->paper_max))
                                 : nlohmann::ordered_json(nullptr);
    if (!t.error.empty()) q["error"] = t.error;
    targets.push_back(q);
  }
  j["targets"] = targets;
  j["points"] = r.points;
  j["runs"] = r.runs_executed + r.runs_cached;
  j["runs_executed"] = r.runs_executed;
  j["runs_cached"] = r.runs_cached;
  j["runs_failed"] = r.runs_failed;
  j["failures"] = r.failures;
  return j;
}

std::string calibrationMarkdown(const CalibrationSpec& spec, const CalibrationResult& r) {
  std::ostringstream os;
  os << "# Calibration on Room\n\n";
  os << "Spec `" << spec.path << "`; " << r.points << " parameter points, "
     << r.runs_executed + r.runs_cached << " runs (" << r.runs_cached << " from an earlier fit, "
     << r.runs_failed << " failed); objective "
     << (std::isfinite(r.objective) ? formatNumber(r.objective) : std::string("n/a"))
     << " (sum of weighted squared log-ratio errors).\n\n";
  if (!spec.structure.empty()) {
    os << "Structure held fixed:";
    for (const sweep::Setting& f : spec.structure)
      os << " `" << f.key << "=" << f.value << "`";
    os << ".\n\n";
  }
  os << "| parameter | fitted | start | plausible range | model gap |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const FitParameter& p = spec.parameters[i];
    os << "| " << p.key << " | " << parameterText(p, p.valueAt(r.values[i])) << " | "
       << parameterText(p, p.valueAt(p.start)) << " | " << formatNumber(p.rangeMin()) << "–"
       << formatNumber(p.rangeMax()) << " | "
       << (r.at_min[i]   ? "yes (at min)"
           : r.at_max[i] ? "yes (at max)"
                         : "no")
       << " |\n";
  }
  os << "\n| figure | weight | model | paper | residual (log) | error | source |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const TargetResult& t : r.targets) {
    const std::string u = t.figure->unit.empty() ? "" : " " + t.figure->unit;
    os << "| " << t.figure->id << " | " << formatNumber(t.weight) << " | "
       << (t.model ? formatNumber(*t.model) + u : "failed: " + t.error) << " | "
       << t.figure->paperText() << " | " << (t.model ? formatNumber(t.residual) : "") << " | "
       << (t.model
               ? formatNumber(percentError(*t.model, t.figure->paper_min, t.figure->paper_max)) +
                     " %"
               : "")
       << " | " << t.figure->source << " |\n";
  }
  if (!r.failures.empty()) {
    os << "\nFailed runs:\n\n";
    for (const std::string& f : r.failures)
      os << "- " << f << "\n";
  }
  return os.str();
}

nlohmann::ordered_json fittedConfigJson(const CalibrationSpec& spec, const PaperFigures& figures,
                                        const CalibrationResult& r) {
  nlohmann::ordered_json j;
  nlohmann::ordered_json prov;
  prov["what"] = "structural parameters fitted on Room by gleanmer-vp calibrate";
  prov["spec"] = spec.path;
  prov["figures"] = figures.path;
  std::vector<std::string> ids;
  for (const FitTarget& t : spec.targets)
    ids.push_back(t.figure);
  prov["targets"] = ids;
  prov["objective"] =
      std::isfinite(r.objective) ? nlohmann::ordered_json(r.objective) : nlohmann::ordered_json();
  j["$provenance"] = prov;
  for (const sweep::Setting& f : spec.structure)
    j[f.key] = spec.structure_values.at(f.key);
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const FitParameter& p = spec.parameters[i];
    const double value = p.valueAt(r.values[i]);
    if (p.integer && (p.values.empty() || value == std::round(value))) {
      j[p.key] = std::llround(value);
    } else {
      j[p.key] = value;
    }
  }
  return j;
}

int runCalibrateCommand(const CalibrateCommandOptions& o, const config::ParamRegistry& registry,
                        std::ostream& out, std::ostream& err) {
  CalibrationSpec spec;
  PaperFigures figures;
  try {
    if (o.spec.empty()) throw InputError("calibrate", "--spec", "a spec file is required");
    spec = CalibrationSpec::load(o.spec, registry);
    const std::string figures_file = !o.figures.empty() ? o.figures
                                     : !spec.figures_file.empty()
                                         ? spec.figures_file
                                         : defaultPaperFiguresFile().string();
    figures = PaperFigures::load(figures_file);
    spec.check(figures);
  } catch (const InputError& e) {
    err << "gleanmer-vp calibrate: " << e.what() << '\n';
    return 120;
  }
  RunnerSetup setup = o.runner;
  if (setup.frames < 0) setup.frames = spec.frames;
  setup.tum_path.clear();
  RunCache runs(setup, o.out / "runs");
  const CalibrationResult r = fit(spec, figures, runs, out);
  try {
    writeText(o.out / "calibration.json", calibrationJson(spec, figures, r).dump(2) + "\n");
    writeText(o.out / "calibration.md", calibrationMarkdown(spec, r));
    if (!o.write.empty()) {
      writeText(o.write, fittedConfigJson(spec, figures, r).dump(2) + "\n");
    }
  } catch (const output_file::OutputFileError& e) {
    err << "gleanmer-vp calibrate: " << e.what() << '\n';
    return 1;
  }
  out << calibrationMarkdown(spec, r);
  out << "wrote " << (o.out / "calibration.json").string() << " and calibration.md"
      << (o.write.empty() ? "" : ", " + o.write) << '\n';
  if (!r.failures.empty() || !std::isfinite(r.objective)) {
    err << "gleanmer-vp calibrate: " << r.failures.size() << " runs failed (listed in "
        << (o.out / "calibration.md").string() << ")\n";
    return 1;
  }
  return 0;
}

}  // namespace gleanmer::calibration
