#pragma once
// The runs behind figures, each `gleanmer-vp run` (or a --runner command) as its own process
// through the sweep runner, N in parallel, in <dir>/<point>/<scene>__<settings>/. A run whose
// folder holds a complete result of the very same command is not run again, so an interrupted
// calibration or validation resumes where it stopped.
#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gleanmer/calibration/paper_figures.h"

namespace gleanmer::calibration {

struct RunnerSetup {
  // argv template as for `gleanmer-vp sweep --runner`: {scenario}, {out}, {sets}.
  std::vector<std::string> command;
  std::vector<std::string> configs;  // --config files given to every run, in order
  int frames = -1;                   // --frames N for every run (-1: the run's default)
  unsigned jobs = 0;                 // processes at once (0: the number of cores)
  // A run of this scene replaces "--scenario {scenario}" in the command by "--tum <path>".
  std::string tum_scene;
  std::string tum_path;
};

struct RunRequest {
  std::string point;                   // folder of the parameter point ("" : none)
  std::vector<sweep::Setting> params;  // the point's settings, before the run's own
  RunSpec run;
};

struct RunOutcome {
  std::optional<nlohmann::json> report;
  std::string error;  // empty when the run succeeded
  bool cached = false;
  std::filesystem::path dir;
};

class RunCache {
 public:
  RunCache(RunnerSetup setup, const std::filesystem::path& dir);
  // Runs the requests that have no complete result yet (all of one call in parallel) and returns
  // one outcome per request, in order. Progress lines go to `log`.
  std::vector<RunOutcome> run(const std::vector<RunRequest>& requests, std::ostream& log);
  std::size_t executed() const { return executed_; }
  std::size_t cached() const { return cached_; }
  std::size_t failed() const { return failed_; }

 private:
  sweep::RunnerOptions options(const std::string& scene) const;
  RunnerSetup setup_;
  std::filesystem::path dir_;
  std::size_t executed_ = 0;
  std::size_t cached_ = 0;
  std::size_t failed_ = 0;
};

}  // namespace gleanmer::calibration
