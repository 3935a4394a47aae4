#include "gleanmer/calibration/validation.h"

#include <algorithm>
#include <map>
#include <ostream>
#include <sstream>

#include "gleanmer/config/json_reader.h"
#include "gleanmer/output_file/output_file.h"

namespace gleanmer::calibration {

namespace {

constexpr const char* kTumScene = "tum";

std::string cell(const std::optional<double>& v, const std::string& unit,
                 const std::string& error) {
  if (!v) return "n/a: " + error;
  return formatNumber(*v) + (unit.empty() ? "" : " " + unit);
}

std::string errorCell(const std::optional<double>& v, const PaperFigure& f) {
  if (!v) return "";
  const double e = percentError(*v, f.paper_min, f.paper_max);
  return (e > 0 ? "+" : "") + formatNumber(e) + " %";
}

nlohmann::ordered_json optionalNumber(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

// The power corner a figure's metric reads ("" for other metrics).
std::string powerCorner(const PaperFigure& f) {
  if (f.ratio) return "";
  if (f.metric.key == "construction_mw") return "construction";
  if (f.metric.key == "query_mw") return "query";
  return "";
}

bool energyFactorFitted(const PaperFigure& f, const RunSpec& run,
                        const std::map<RunSpec, const nlohmann::json*>& reports) {
  const std::string corner = powerCorner(f);
  auto it = reports.find(run);
  if (corner.empty() || it == reports.end() || it->second == nullptr) return false;
  const nlohmann::json::json_pointer p("/power/" + corner + "/calibration/status");
  return it->second->contains(p) && it->second->at(p) == "calibrated";
}

}  // namespace

std::string ValidationRow::status() const {
  return fitted ? "fitted" : energy_factor ? "fitted (energy factor)" : "predicted";
}

std::set<std::string> fittedFigures(const std::filesystem::path& path) {
  const std::string file = path.string();
  nlohmann::json j;
  try {
    j = config::readJsonFile(path, "calibration file");
  } catch (const config::JsonInputError& e) {
    throw InputError(e.what());
  }
  if (!j.is_object() || j.value("calibration_format", "") != "gleanmer-calibration/1") {
    throw InputError(file, "calibration_format", "expected \"gleanmer-calibration/1\"");
  }
  if (!j.contains("targets") || !j["targets"].is_array()) {
    throw InputError(file, "targets", "expected an array");
  }
  std::set<std::string> ids;
  for (const auto& t : j["targets"]) {
    if (!t.is_object() || !t.contains("figure") || !t["figure"].is_string()) {
      throw InputError(file, "targets", "expected objects with a \"figure\" id");
    }
    ids.insert(t["figure"].get<std::string>());
  }
  return ids;
}

Validation validate(const PaperFigures& figures, const std::vector<std::string>& scenes,
                    const std::set<std::string>& fitted, bool with_tum, RunCache& runs,
                    std::ostream& log) {
  Validation v;
  v.with_tum = with_tum;
  std::vector<RunSpec> needed;
  auto need = [&](RunSpec r) {
    if (std::find(needed.begin(), needed.end(), r) == needed.end()) needed.push_back(r);
  };
  for (const PaperFigure& f : figures.figures) {
    if (std::find(scenes.begin(), scenes.end(), f.scene) == scenes.end()) continue;
    ValidationRow row;
    row.figure = &f;
    row.fitted = fitted.count(f.id) > 0;
    v.rows.push_back(row);
    for (RunSpec r : f.runs()) {
      need(r);
      if (with_tum && f.scene == kCalibrationScene) {
        r.scene = kTumScene;
        need(r);
      }
    }
  }
  std::vector<RunRequest> requests;
  for (const RunSpec& r : needed)
    requests.push_back({"", {}, r});
  const std::vector<RunOutcome> outcomes = runs.run(requests, log);
  std::map<RunSpec, const nlohmann::json*> reports;
  std::map<RunSpec, std::string> errors;
  for (std::size_t i = 0; i < needed.size(); ++i) {
    reports[needed[i]] = outcomes[i].report ? &*outcomes[i].report : nullptr;
    if (!outcomes[i].error.empty()) {
      errors[needed[i]] = outcomes[i].error;
      log << "  run " << needed[i].name() << " failed: " << outcomes[i].error << '\n';
    }
  }
  for (ValidationRow& row : v.rows) {
    row.model = figureValue(*row.figure, reports, row.error);
    row.energy_factor = energyFactorFitted(*row.figure, row.figure->runs()[0], reports);
    if (with_tum && row.figure->scene == kCalibrationScene) {
      PaperFigure tum = *row.figure;
      tum.scene = kTumScene;
      row.tum = figureValue(tum, reports, row.tum_error);
    }
  }
  v.runs_executed = runs.executed();
  v.runs_cached = runs.cached();
  v.runs_failed = runs.failed();
  return v;
}

std::string validationMarkdown(const Validation& v, const std::string& figures_file) {
  std::ostringstream os;
  os << "# Validation against the paper\n\n";
  os << "Figures from `" << figures_file << "`; " << v.runs_executed + v.runs_cached << " runs ("
     << v.runs_cached << " from an earlier validation, " << v.runs_failed
     << " failed). *fitted*: a target of the calibration; *fitted (energy factor)*: a power "
        "figure of the scene its energy factor was fitted on (power/tables/calibration.json); "
        "*predicted*: neither. Error: to the nearer end of a published range (0 inside it).";
  if (v.with_tum) {
    os << " TUM fr1: a real sequence (a different one from the paper's Room), compared with "
          "Room's figures.";
  }
  os << "\n\n| figure | scene | model | paper | error | status | source |";
  if (v.with_tum) os << " TUM fr1 (different sequence) | TUM error |";
  os << "\n|---|---|---|---|---|---|---|";
  if (v.with_tum) os << "---|---|";
  os << "\n";
  for (const ValidationRow& r : v.rows) {
    const PaperFigure& f = *r.figure;
    os << "| " << f.id << " (" << f.description << ") | " << f.scene << " | "
       << cell(r.model, f.unit, r.error) << " | " << f.paperText() << " | " << errorCell(r.model, f)
       << " | " << r.status() << " | " << f.source << " |";
    if (v.with_tum) {
      if (f.scene == kCalibrationScene) {
        os << " " << cell(r.tum, f.unit, r.tum_error) << " | " << errorCell(r.tum, f) << " |";
      } else {
        os << " | |";
      }
    }
    os << "\n";
  }
  return os.str();
}

nlohmann::ordered_json validationJson(const Validation& v, const std::string& figures_file) {
  nlohmann::ordered_json j;
  j["validation_format"] = "gleanmer-validation/1";
  j["figures"] = figures_file;
  j["runs"] = v.runs_executed + v.runs_cached;
  j["runs_executed"] = v.runs_executed;
  j["runs_cached"] = v.runs_cached;
  j["runs_failed"] = v.runs_failed;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const ValidationRow& r : v.rows) {
    const PaperFigure& f = *r.figure;
    nlohmann::ordered_json q;
    q["figure"] = f.id;
    q["scene"] = f.scene;
    q["description"] = f.description;
    q["kind"] = f.ratio ? "ratio" : "metric";
    q["metric"] = f.metric.key;
    q["model"] = optionalNumber(r.model);
    q["paper_min"] = f.paper_min;
    q["paper_max"] = f.paper_max;
    q["unit"] = f.unit;
    q["error_percent"] =
        r.model ? nlohmann::ordered_json(percentError(*r.model, f.paper_min, f.paper_max))
                : nlohmann::ordered_json(nullptr);
    q["status"] = r.status();
    q["source"] = f.source;
    if (!r.error.empty()) q["error"] = r.error;
    if (v.with_tum && f.scene == kCalibrationScene) {
      q["tum"] = optionalNumber(r.tum);
      if (!r.tum_error.empty()) q["tum_error"] = r.tum_error;
    }
    rows.push_back(q);
  }
  j["rows"] = rows;
  return j;
}

int runValidateCommand(const ValidateCommandOptions& o, std::ostream& out, std::ostream& err) {
  PaperFigures figures;
  std::set<std::string> fitted;
  try {
    figures =
        PaperFigures::load(o.figures.empty() ? defaultPaperFiguresFile().string() : o.figures);
    if (o.scenes.empty()) throw InputError("validate", "--scenes", "no scene given");
    for (const std::string& s : o.scenes) {
      const bool known = std::any_of(figures.figures.begin(), figures.figures.end(),
                                     [&](const PaperFigure& f) { return f.scene == s; });
      if (!known) throw InputError(figures.path, "scene", "no figure of scene '" + s + "'");
    }
    if (!o.calibration.empty()) {
      fitted = fittedFigures(o.calibration);
      for (const std::string& id : fitted) {
        if (figures.find(id) == nullptr) {
          throw InputError(o.calibration, "targets",
                           "figure '" + id + "' is not in " + figures.path);
        }
      }
    }
  } catch (const InputError& e) {
    err << "gleanmer-vp validate: " << e.what() << '\n';
    return 120;
  }
  RunnerSetup setup = o.runner;
  const bool with_tum = !setup.tum_path.empty();
  if (with_tum) setup.tum_scene = kTumScene;
  RunCache runs(setup, o.out / "runs");
  const Validation v = validate(figures, o.scenes, fitted, with_tum, runs, out);
  const std::string md = validationMarkdown(v, figures.path);
  try {
    output_file::OutputFile::writeFile((o.out / "validation.md").string(), md);
    output_file::OutputFile::writeFile((o.out / "validation.json").string(),
                                       validationJson(v, figures.path).dump(2) + "\n");
  } catch (const output_file::OutputFileError& e) {
    err << "gleanmer-vp validate: " << e.what() << '\n';
    return 1;
  }
  out << md;
  // A metric a successful run does not report (the ROC-AUC of a sequence without ground truth)
  // is shown as n/a; only failed runs fail the command.
  if (v.runs_failed > 0) {
    err << "gleanmer-vp validate: " << v.runs_failed
        << " runs failed; the table marks the figures without a value\n";
    return 1;
  }
  return 0;
}

}  // namespace gleanmer::calibration
