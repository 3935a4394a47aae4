#include "calibration_commands.h"

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "gleanmer/apps/sweep_commands.h"
#include "gleanmer/calibration/calibration.h"
#include "gleanmer/calibration/validation.h"
#include "gleanmer/platform/config.h"

namespace gleanmer::vp {

namespace {

[[noreturn]] void finish(int rc) {
  if (rc == 0) throw CLI::Success();
  throw CLI::RuntimeError(rc);
}

// The options both commands share: how the runs run.
struct RunnerCli {
  std::string runner;
  calibration::RunnerSetup setup;
  calibration::RunnerSetup resolve() const {
    calibration::RunnerSetup s = setup;
    s.command = apps::runnerCommand(runner);
    return s;
  }
};

void addRunnerOptions(CLI::App& sub, RunnerCli& r) {
  sub.add_option("--jobs,-j", r.setup.jobs, "runs at once (default: number of cores)");
  sub.add_option("--config", r.setup.configs,
                 "configuration file given to every run (repeatable, e.g. a fitted layer)")
      ->check(CLI::ExistingFile);
  sub.add_option("--runner", r.runner,
                 "command template instead of '<this program> run --scenario {scenario} --out "
                 "{out}'; --set pairs go at {sets} or at the end");
}

}  // namespace

void addCalibrateCommand(CLI::App& app) {
  auto o = std::make_shared<calibration::CalibrateCommandOptions>();
  auto r = std::make_shared<RunnerCli>();
  CLI::App* sub = app.add_subcommand(
      "calibrate",
      "fit at most six structural parameters, each inside its declared plausible range, to "
      "Room's published figures (docs/calibration.md)");
  sub->footer(
      "The spec (JSON, format gleanmer-calibration-spec/1) names the parameters (keys with a "
      "plausible range), the target figure ids of the paper-figures file (Room figures only), "
      "their weights, the frames per run and the point budget. The search is a deterministic "
      "coordinate search with shrinking steps (integers stay integers); each point runs "
      "`gleanmer-vp run` once per run its targets need (ratio figures: both runs), -j at a time, "
      "cached in DIR/runs so an interrupted fit resumes. Objective: sum of weighted squared "
      "log-ratio errors (0 inside a published range). Writes DIR/calibration.json and "
      "calibration.md: fitted values, plausible ranges, model-gap flags (a value at an end of "
      "its range), every target's model, paper value and residual, the number of runs. "
      "Exit 0 fitted, 1 runs failed (results still written), 120 bad input.");
  sub->add_option("--spec", o->spec, "calibration spec file")->required()->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "output folder (calibration.json, calibration.md, runs/)")
      ->required();
  sub->add_option("--figures", o->figures,
                  "paper-figures file (default: the spec's, else " +
                      calibration::defaultPaperFiguresFile().string() + ")")
      ->check(CLI::ExistingFile);
  sub->add_option("--write", o->write,
                  "also write the fitted values as a configuration file (load it with --config)");
  addRunnerOptions(*sub, *r);
  sub->callback([o, r] {
    o->runner = r->resolve();
    finish(
        calibration::runCalibrateCommand(*o, platform::platformRegistry(), std::cout, std::cerr));
  });
}

void addValidateCommand(CLI::App& app) {
  auto o = std::make_shared<calibration::ValidateCommandOptions>();
  auto r = std::make_shared<RunnerCli>();
  auto scenes = std::make_shared<std::string>("room,city,forest");
  CLI::App* sub = app.add_subcommand(
      "validate",
      "run what the paper's figures need and write one table: figure, scene, model, paper, "
      "error, fitted or predicted (docs/calibration.md)");
  sub->footer(
      "Writes DIR/validation.md and validation.json. A figure is 'fitted' when it is a target "
      "of the calibration file given with --calibration, else 'predicted'. Ratio figures "
      "(cache, batch, FGBG, Fig. 7c) run both settings; area figures come from the report's "
      "area section. --tum adds a column of Room's figures on a real TUM RGB-D sequence "
      "(a different sequence from the paper's Room). Runs are cached in DIR/runs. Exit 0, "
      "1 when runs failed (their figures show n/a with the reason), 120 bad input.");
  sub->add_option("--out", o->out, "output folder")->required();
  sub->add_option("--scenes", *scenes, "comma-separated scenes")->capture_default_str();
  sub->add_option(
         "--figures", o->figures,
         "paper-figures file (default: " + calibration::defaultPaperFiguresFile().string() + ")")
      ->check(CLI::ExistingFile);
  sub->add_option("--calibration", o->calibration,
                  "calibration.json of `gleanmer-vp calibrate`: its targets are marked fitted")
      ->check(CLI::ExistingFile);
  sub->add_option("--tum", r->setup.tum_path,
                  "TUM RGB-D sequence folder (e.g. fr1): an extra column")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--frames", r->setup.frames, "frames per run (default: each scene's)")
      ->check(CLI::PositiveNumber);
  addRunnerOptions(*sub, *r);
  sub->callback([o, r, scenes] {
    o->runner = r->resolve();
    o->scenes.clear();
    std::stringstream ss(*scenes);
    for (std::string s; std::getline(ss, s, ',');)
      if (!s.empty()) o->scenes.push_back(s);
    finish(calibration::runValidateCommand(*o, std::cout, std::cerr));
  });
}

}  // namespace gleanmer::vp
