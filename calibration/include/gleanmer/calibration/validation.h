#pragma once
// Validation against the paper (docs/calibration.md): runs what the selected figures need and
// writes one table of figure, scene, model, paper, error and whether the figure was a target of
// the calibration ("fitted") or not ("predicted"); optionally a column for a real sequence (TUM
// fr1, compared with Room's figures).
#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "gleanmer/calibration/paper_figures.h"
#include "gleanmer/calibration/run_cache.h"

namespace gleanmer::calibration {

struct ValidationRow {
  const PaperFigure* figure = nullptr;
  std::optional<double> model;
  std::string error;  // why there is no model value
  bool fitted = false;
  // A power figure whose run's report says its corner's energy factor was fitted on this very
  // scene (report power.<corner>.calibration.status "calibrated", power/tables/calibration.json).
  bool energy_factor = false;
  std::string status() const;  // "fitted", "fitted (energy factor)" or "predicted"
  std::optional<double> tum;   // the real sequence's value (Room figures, with --tum)
  std::string tum_error;
};

struct Validation {
  std::vector<ValidationRow> rows;
  bool with_tum = false;
  std::size_t runs_executed = 0, runs_cached = 0, runs_failed = 0;
};

// The figure ids a calibration file (calibration.json) fitted. Throws InputError.
std::set<std::string> fittedFigures(const std::filesystem::path& calibration_file);

// Runs the figures of `scenes` (and, with a TUM path in `runs`, Room's figures on it).
Validation validate(const PaperFigures& figures, const std::vector<std::string>& scenes,
                    const std::set<std::string>& fitted, bool with_tum, RunCache& runs,
                    std::ostream& log);

std::string validationMarkdown(const Validation& v, const std::string& figures_file);
nlohmann::ordered_json validationJson(const Validation& v, const std::string& figures_file);

struct ValidateCommandOptions {
  std::filesystem::path out;
  std::vector<std::string> scenes = {"room", "city", "forest"};
  std::string figures;      // empty: defaultPaperFiguresFile()
  std::string calibration;  // calibration.json whose targets are "fitted"
  RunnerSetup runner;       // tum_path set: the TUM column
};

// 0: every run succeeded (a metric a run does not report shows as n/a); 1: some runs failed
// (the table says which figures lack a value); 120: bad input.
int runValidateCommand(const ValidateCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace gleanmer::calibration
