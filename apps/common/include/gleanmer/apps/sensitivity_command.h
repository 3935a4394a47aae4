#pragma once
// The `sensitivity` subcommand of gleanmer-vp (docs/sensitivity.md):
//
//   gleanmer-vp sensitivity --out DIR [--keys K1,K2,...] [--scenario S] [--frames N] [-j N]
//                           [--runner "CMD ARG... {out} {scenario} {sets}"] [--set K=V]...
//
// Without --keys it moves every parameter of `registry` that declares a plausible range. Register
// with addSensitivityCommand(app, registry) before app.parse(); like `sweep` it runs from its CLI11
// callback and ends parsing with CLI::Success (exit 0) or CLI::RuntimeError(code) (1: some point
// failed, the outputs still written and the failure in them; 120: bad input, one line on stderr).
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "gleanmer/config/config.h"

namespace CLI {
class App;
}

namespace gleanmer::apps {

struct SensitivityCommandOptions {
  std::filesystem::path out;
  std::vector<std::string> keys;  // empty: every parameter with a plausible range
  std::string scenario = "room";
  int frames = -1;                // --frames N passed to every run (-1: the runs' default)
  unsigned jobs = 0;              // processes at once; 0 = number of cores
  std::string runner;             // argv template split on whitespace; default: this program
  std::vector<std::string> sets;  // key=value for every point (the default point's values)
  bool quiet = false;
};

int runSensitivityCommand(const SensitivityCommandOptions& options,
                          const config::ParamRegistry& registry, std::ostream& out,
                          std::ostream& err);
void addSensitivityCommand(CLI::App& app, const config::ParamRegistry& registry);

}  // namespace gleanmer::apps
