#pragma once
// Structural calibration (docs/calibration.md): at most six named parameters are moved, each
// inside its declared plausible range (config::ParamSpec::plausible_min/max), so that the model's
// Room figures come close to the paper's. The search is deterministic and bounded: a coordinate
// search with shrinking steps (integers stay integers), every candidate point a set of runs
// through RunCache (cached per point, so an interrupted fit resumes). Objective: the sum of
// weighted squared log-ratio errors (0 inside a published range).
#include <cmath>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gleanmer/calibration/paper_figures.h"
#include "gleanmer/calibration/run_cache.h"
#include "gleanmer/config/config.h"

namespace gleanmer::calibration {

inline constexpr std::size_t kMaxParameters = 6;

struct FitParameter {
  std::string key;
  double min = 0;  // the plausible range; for a discrete parameter the index range 0..n-1
  double max = 0;
  bool integer = false;
  double start = 0;    // where the search starts (for a discrete parameter an index)
  std::string reason;  // why the range is plausible
  // A discrete parameter (e.g. a power-of-two width): the values it may take, ascending, inside
  // the plausible range. The search moves over their indices.
  std::vector<double> values;

  // The configuration value of search coordinate x.
  double valueAt(double x) const {
    return values.empty() ? x : values[static_cast<std::size_t>(std::llround(x))];
  }
  double rangeMin() const { return values.empty() ? min : values.front(); }
  double rangeMax() const { return values.empty() ? max : values.back(); }
};

struct FitTarget {
  std::string figure;
  double weight = 1;
};

// The spec file (format "gleanmer-calibration-spec/1"):
//   {"format": ..., "parameters": [KEY | {"key": KEY, "start": V}], "targets": [ID | {"figure":
//    ID, "weight": W}], "frames": N, "max_points": N, "figures": FILE}
struct CalibrationSpec {
  std::string path;
  std::vector<FitParameter> parameters;
  std::vector<FitTarget> targets;
  // Structure held fixed for every run of the fit (e.g. accel.frame_pipeline_depth=2): not
  // fitted, written into the fitted configuration with the fitted values.
  std::vector<sweep::Setting> structure;
  nlohmann::json structure_values = nlohmann::json::object();  // the same, as written
  int frames = -1;                                             // -1: the run's default
  std::size_t max_points = 60;                                 // parameter points evaluated at most
  std::string figures_file;                                    // empty: the caller's default
  // Throws InputError naming the file and key: > 6 parameters, an unknown key or one without a
  // plausible range, a target that is not a Room figure of `figures`, bad values.
  static CalibrationSpec load(const std::filesystem::path& file,
                              const config::ParamRegistry& registry);
  void check(const PaperFigures& figures) const;  // the target ids; throws InputError
};

struct TargetResult {
  const PaperFigure* figure = nullptr;
  double weight = 1;
  std::optional<double> model;
  double residual = 0;  // log(model / paper), 0 inside a range
  std::string error;    // why there is no model value
};

struct CalibrationResult {
  std::vector<double> values;  // per parameter, fitted
  std::vector<bool> at_min, at_max;
  double objective = 0;
  std::vector<TargetResult> targets;
  std::size_t points = 0;  // parameter points evaluated
  std::size_t runs_executed = 0, runs_cached = 0, runs_failed = 0;
  std::vector<std::string> failures;  // "point: run: error"
};

// `value` as --set text: integers without a decimal point, otherwise the shortest exact form.
std::string parameterText(const FitParameter& p, double value);

// The fit. Throws InputError when the starting point has no result at all.
CalibrationResult fit(const CalibrationSpec& spec, const PaperFigures& figures, RunCache& runs,
                      std::ostream& log);

nlohmann::ordered_json calibrationJson(const CalibrationSpec& spec, const PaperFigures& figures,
                                       const CalibrationResult& r);
std::string calibrationMarkdown(const CalibrationSpec& spec, const CalibrationResult& r);
// The fitted values as a configuration file (loadable with --config); "$provenance" says where
// they came from (config::Config ignores top-level keys that start with '$').
nlohmann::ordered_json fittedConfigJson(const CalibrationSpec& spec, const PaperFigures& figures,
                                        const CalibrationResult& r);

struct CalibrateCommandOptions {
  std::string spec;
  std::filesystem::path out;
  std::string figures;  // overrides the spec's and the default
  std::string write;    // --write FILE
  RunnerSetup runner;   // command template, jobs, configs
};

// 0: fitted; 1: some runs failed (results still written); 120: bad input (one line on err).
int runCalibrateCommand(const CalibrateCommandOptions& options,
                        const config::ParamRegistry& registry, std::ostream& out,
                        std::ostream& err);

}  // namespace gleanmer::calibration
