#include "gleanmer/apps/sensitivity_command.h"

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "gleanmer/apps/sweep_commands.h"
#include "gleanmer/output_file/output_file.h"
#include "gleanmer/sensitivity/sensitivity.h"
#include "gleanmer/sweep/sweep.h"

namespace gleanmer::apps {

namespace {

int runChecked(const SensitivityCommandOptions& o, const config::ParamRegistry& registry,
               std::ostream& out, std::ostream& err) {
  using namespace gleanmer::sensitivity;
  if (o.out.empty()) throw SensitivityError("--out DIR is required");
  SensitivityPlan plan = makePlan(registry, o.keys, o.sets, o.scenario, o.frames);
  sweep::RunnerOptions ro;
  ro.command = runnerCommand(o.runner);
  if (ro.command.empty()) throw SensitivityError("empty --runner");
  if (o.frames >= 0) {
    ro.command.push_back("--frames");
    ro.command.push_back(std::to_string(o.frames));
  }
  ro.scenario = o.scenario;
  ro.out_dir = o.out;
  ro.jobs = o.jobs;
  // Before any point runs: the command must not fail at its end for want of a folder.
  if (const std::string p = output_file::outputFolderProblem(o.out.string()); !p.empty()) {
    throw SensitivityError("--out '" + o.out.string() + "': " + p);
  }
  std::size_t done = 0;
  const auto results = sweep::runSweep(plan.points, ro, [&](const sweep::PointResult& r) {
    ++done;
    if (!o.quiet) {
      out << "[" << done << "/" << plan.points.size() << "] " << r.point.name << ": "
          << (r.ok() ? "ok" : r.error) << '\n';
    }
  });
  const SensitivityResult result = collectResult(std::move(plan), results);
  writeSensitivity(result, o.out);
  const std::size_t failed = result.failedPoints();
  out << "sensitivity: " << (o.out / "sensitivity.md").string() << " ("
      << result.plan.parameters.size() << " parameters, " << result.plan.points.size()
      << " points, " << failed << " failed)\n";
  if (failed) {
    err << "sensitivity: " << failed << " of " << result.plan.points.size()
        << " points failed (shown in the table)\n";
    return kCommandPointFailed;
  }
  return kCommandOk;
}

}  // namespace

int runSensitivityCommand(const SensitivityCommandOptions& o,
                          const config::ParamRegistry& registry, std::ostream& out,
                          std::ostream& err) {
  try {
    return runChecked(o, registry, out, err);
  } catch (const std::exception& e) {
    err << "sensitivity: " << e.what() << '\n';
    return kCommandBadInput;
  }
}

void addSensitivityCommand(CLI::App& app, const config::ParamRegistry& registry) {
  auto o = std::make_shared<SensitivityCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "sensitivity",
      "move each parameter alone to -50 % and +100 % of its default (one run per point, N in "
      "parallel) and report the change of fps, cps, construction and query mW and accelerator "
      "mm2: DIR/sensitivity.md (sorted by the largest effect per figure), sensitivity.json, "
      "tornado_<figure>.svg");
  sub->add_option("--out", o->out, "output folder: one folder per point + sensitivity.* and "
                                   "tornado_*.svg")
      ->required();
  sub->add_option("--keys", o->keys,
                  "numeric keys to move, comma-separated (default: every parameter with a "
                  "plausible range, shown in braces by --print-config)")
      ->delimiter(',');
  sub->add_option("--scenario", o->scenario, "scenario of every run")->capture_default_str();
  sub->add_option("--frames", o->frames, "--frames N passed to every run")
      ->check(CLI::Range(1, 100000000));
  sub->add_option("--jobs,-j", o->jobs, "processes at once (default: number of cores)");
  sub->add_option("--runner", o->runner,
                  "command template instead of '<this program> run --scenario {scenario} --out "
                  "{out}'; --set pairs go at {sets} or at the end");
  sub->add_option("--set", o->sets,
                  "key=value for every point (repeatable); it also sets the default point's "
                  "value of a moved key");
  sub->add_flag("--quiet,-q", o->quiet, "no progress line per point");
  sub->footer(
      "Integer moves are rounded and at least 1 away from the default; a move outside the valid "
      "range is clamped to it (noted), one that cannot leave the default (at a bound, a float "
      "default of 0, no power of two) is reported as impossible. Exit codes: 0 every point ok, 1 "
      "some point failed (shown in the table), 120 bad input.");
  sub->callback([o, &registry] {
    const int rc = runSensitivityCommand(*o, registry, std::cout, std::cerr);
    if (rc == 0) throw CLI::Success();
    throw CLI::RuntimeError(rc);
  });
}

}  // namespace gleanmer::apps
