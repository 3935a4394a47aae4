#include "gleanmer/apps/sweep_commands.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "gleanmer/config/json_reader.h"
#include "gleanmer/output_file/output_file.h"
#include "gleanmer/sweep/comparison.h"
#include "gleanmer/power/report_writer.h"
#include "gleanmer/sweep/sweep.h"
#include "gleanmer/power/table_error.h"

namespace gleanmer::apps {

using namespace gleanmer::sweep;  // the commands drive the sweep and comparison library

std::vector<std::string> splitWords(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> out;
  for (std::string w; is >> w;)
    out.push_back(w);
  return out;
}

std::vector<std::string> runnerCommand(const std::string& runner) {
  return runner.empty() ? defaultRunnerCommand() : splitWords(runner);
}

std::vector<std::string> defaultRunnerCommand() {
  std::string self = "gleanmer-vp";
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) self = exe.string();
  return {self, "run", "--scenario", "{scenario}", "--out", "{out}"};
}

namespace {

bool allDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// `slurm` is null for a local sweep without --resume: then the file is exactly as before the
// Slurm backend existed.
nlohmann::ordered_json sweepJson(const std::string& scenario,
                                 const std::vector<PointResult>& results, std::size_t baseline,
                                 const SlurmSweepOutcome* slurm, bool extended) {
  nlohmann::ordered_json j;
  j["sweep_format"] = "gleanmer-sweep-result/1";
  j["scenario"] = scenario;
  j["baseline"] = baseline;
  if (slurm) {
    j["backend"] = "slurm";
    j["job_id"] = slurm->job_id;
    j["array"] = slurm->array;
    j["complete"] = slurm->complete();
    j["incomplete"] = slurm->incomplete;
  }
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const PointResult& r : results) {
    nlohmann::ordered_json settings = nlohmann::ordered_json::object();
    for (const Setting& s : r.point.settings)
      settings[s.key] = s.value;
    nlohmann::ordered_json p = {{"index", r.point.index}, {"name", r.point.name},
                                {"settings", settings},   {"dir", r.dir.string()},
                                {"argv", r.argv},         {"exit_code", r.exit_code},
                                {"ok", r.ok()},           {"error", r.error}};
    if (extended) {
      p["skipped"] = r.skipped;
      p["not_run"] = r.not_run;
      p["log_tail"] = r.log_tail;
    }
    points.push_back(p);
  }
  j["points"] = points;
  return j;
}

void printTail(std::ostream& out, const std::string& tail) {
  std::istringstream is(tail);
  for (std::string line; std::getline(is, line);)
    out << "    | " << line << '\n';
}

}  // namespace

namespace {

// `gleanmer-vp sweep` as named steps: plan (points, baseline, metrics), set up the runner, run
// the points (locally or as a Slurm job array; --dry-run prints the commands instead), report
// (sweep.json, the comparison, the exit code).
class SweepCommand {
 public:
  SweepCommand(const SweepCommandOptions& o, std::ostream& out, std::ostream& err)
      : o_(o), out_(out), err_(err), slurm_(o.backend == "slurm") {}

  int run() {
    plan();
    setUpRunner();
    checkPoints();
    if (o_.dry_run) {
      printDryRun();
      return kCommandOk;
    }
    if (!slurm_ && o_.backend != "local") {
      throw SweepError("unknown --backend '" + o_.backend + "' (local or slurm)");
    }
    // Before any point runs: a sweep must not fail at its end for want of a folder.
    if (const std::string p = output_file::outputFolderProblem(o_.out.string()); !p.empty()) {
      throw SweepError("--out '" + o_.out.string() + "': " + p);
    }
    runPoints();
    return report();
  }

 private:
  void plan() {
    scenario_ = o_.scenario;
    std::vector<Setting> baseline_sel;
    std::vector<std::string> metric_keys = o_.metrics;
    if (!o_.file.empty()) {
      SweepFile f = SweepFile::load(o_.file);
      plan_ = f.plan;
      if (scenario_.empty()) scenario_ = f.scenario;
      baseline_sel = f.baseline;
      if (metric_keys.empty()) metric_keys = f.metrics;
      title_ = "Sweep " + f.name;
      if (f.paper.is_object() && f.paper.contains("claim") && f.paper["claim"].is_string()) {
        claim_ = f.paper["claim"].get<std::string>();
      }
      paper_ranges_ = parseRatioRanges(f.paper);
    }
    // A --set over one of the file's axes replaces its values (the file's order stays).
    for (const std::string& s : o_.sets)
      plan_.setAxis(parseSetOption(s));
    if (!o_.zips.empty()) {
      std::vector<SweepAxis> linked;
      for (const std::string& z : o_.zips)
        linked.push_back(parseSetOption(z, true));
      plan_.addLinkedAxes(std::move(linked));
    }
    if (plan_.axes().empty()) throw SweepError("nothing to sweep: give --set key=v1,v2 or --file");
    metrics_ = selectMetrics(metric_keys);
    // The paper's ranges are checked on their metrics, asked for or not.
    for (const RatioRange& r : paper_ranges_) {
      const bool have = std::any_of(metrics_.begin(), metrics_.end(),
                                    [&](const Metric& m) { return m.key == r.metric; });
      if (!have) metrics_.push_back(selectMetrics({r.metric}).front());
    }
    points_ = plan_.points();
    baseline_ = baselineIndex(baseline_sel);
  }

  // --baseline (an index or a selector), else the sweep file's, else the first point.
  std::size_t baselineIndex(const std::vector<Setting>& from_file) const {
    if (o_.baseline.empty()) return from_file.empty() ? 0 : findPoint(points_, from_file);
    if (!allDigits(o_.baseline)) return findPoint(points_, parseSelector(o_.baseline));
    const std::size_t b = std::stoul(o_.baseline);
    if (b >= points_.size()) {
      throw SweepError("--baseline " + o_.baseline + " is out of range (" +
                       std::to_string(points_.size()) + " points)");
    }
    return b;
  }

  void setUpRunner() {
    ro_.command = runnerCommand(o_.runner);
    if (ro_.command.empty()) throw SweepError("empty --runner");
    for (const std::string& c : o_.configs) {
      ro_.command.push_back("--config");
      ro_.command.push_back(std::filesystem::absolute(c).string());
    }
    if (o_.frames >= 0) {
      ro_.command.push_back("--frames");
      ro_.command.push_back(std::to_string(o_.frames));
    }
    if (o_.no_frame_cache) ro_.command.push_back("--no-frame-cache");
    const bool needs_scenario =
        std::any_of(ro_.command.begin(), ro_.command.end(),
                    [](const auto& a) { return a.find("{scenario}") != std::string::npos; });
    if (needs_scenario && scenario_.empty()) {
      throw SweepError("no scenario: give --scenario or a sweep file with one");
    }
    ro_.scenario = scenario_;
    ro_.out_dir = o_.out;
    ro_.jobs = o_.jobs;
  }

  // Every point's configuration before any point runs (with this program's own run as the
  // runner): one error that lists the points that would fail, instead of N failed runs.
  void checkPoints() const {
    if (!o_.check_point || !o_.runner.empty()) return;
    std::vector<std::string> problems;
    for (const SweepPoint& p : points_) {
      std::vector<std::string> sets;
      for (const Setting& s : p.settings)
        sets.push_back(s.key + "=" + s.value);
      const std::string why = o_.check_point(o_.configs, sets);
      if (!why.empty()) problems.push_back("point " + std::to_string(p.index) + " (" + p.name + "): " + why);
    }
    if (problems.empty()) return;
    std::string msg = std::to_string(problems.size()) + " of " + std::to_string(points_.size()) +
                      " sweep points have a configuration the run refuses; no point was run:";
    for (const std::string& line : problems)
      msg += "\n  " + line;
    msg += "\n(keys that must change together: --zip KEY=v1,v2 --zip OTHER=w1,w2 moves them as "
           "one axis)";
    throw SweepError(msg);
  }

  void printDryRun() const {
    if (slurm_) {
      std::vector<std::size_t> all;
      for (const SweepPoint& p : points_)
        all.push_back(p.index);
      const auto sdir = std::filesystem::absolute(o_.out).lexically_normal() / "slurm";
      const auto a = sbatchCommand(o_.slurm, arraySpec(all, o_.slurm.array_max), sdir,
                                   std::filesystem::current_path());
      for (const std::string& w : a)
        out_ << w << ' ';
      out_ << (sdir / "task.sh").string() << ' ' << (sdir / "plan.tsv").string()
           << "    # one array task per point:\n";
    }
    for (const SweepPoint& p : points_) {
      const auto argv = pointCommand(ro_, p);
      for (std::size_t i = 0; i < argv.size(); ++i)
        out_ << (i ? " " : "") << argv[i];
      out_ << (p.index == baseline_ ? "    # baseline" : "") << '\n';
    }
  }

  void runPoints() {
    std::vector<std::size_t> run;
    for (const SweepPoint& p : points_) {
      if (!o_.resume || !pointComplete(ro_, p)) run.push_back(p.index);
    }
    if (o_.resume) {
      out_ << "resume: " << points_.size() - run.size() << " of " << points_.size()
           << " points complete, " << run.size() << " to run\n";
    }
    const auto progress = [this](const PointResult& r) { showProgress(r); };
    if (slurm_) {
      outcome_ = runSlurmSweep(points_, run, ro_, o_.slurm, progress, out_);
      results_ = outcome_->results;
    } else {
      runLocal(run);
    }
  }

  // The points in `run` on this host; the others were complete (--resume): collected, skipped.
  void runLocal(const std::vector<std::size_t>& run) {
    std::vector<SweepPoint> subset;
    for (std::size_t i : run)
      subset.push_back(points_[i]);
    std::vector<PointResult> ran =
        runSweep(subset, ro_, [this](const PointResult& r) { showProgress(r); });
    results_.resize(points_.size());
    std::vector<bool> have(points_.size(), false);
    for (PointResult& r : ran) {
      const std::size_t i = r.point.index;
      have[i] = true;
      results_[i] = std::move(r);
    }
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (have[i]) continue;
      results_[i] = collectPoint(ro_, points_[i]);
      results_[i].skipped = true;
      showProgress(results_[i]);
    }
  }

  void showProgress(const PointResult& r) {
    ++done_;
    if (!o_.quiet) {
      out_ << "[" << done_ << "/" << points_.size() << "] " << r.point.name << ": "
           << (r.skipped ? "complete, skipped"
               : r.ok()  ? "ok"
                         : r.error)
           << '\n';
    }
    if (slurm_ && !r.ok()) printTail(out_, r.log_tail);
  }

  int report() {
    const bool extended = slurm_ || o_.resume;
    power::writeTextFile(o_.out / "sweep.json", sweepJson(scenario_, results_, baseline_,
                                                   outcome_ ? &*outcome_ : nullptr, extended)
                                                 .dump(2) +
                                             "\n");
    std::size_t failed = 0, not_run = 0;
    std::string still;
    for (const PointResult& r : results_) {
      failed += r.ok() ? 0 : 1;
      not_run += r.not_run ? 1 : 0;
      if (!r.ok()) still += "  " + std::to_string(r.point.index) + " " + r.point.name + "\n";
    }
    const std::size_t n = points_.size();
    Comparison c = compareSweep(title_ + (scenario_.empty() ? "" : " on " + scenario_), results_,
                                baseline_, metrics_);
    c.paper_claim = claim_;
    c.paper_ranges = paper_ranges_;
    const bool incomplete = outcome_ && !outcome_->incomplete.empty();
    if (incomplete) {
      c.partial = std::to_string(n - failed) + " of " + std::to_string(n) + " points ok; " +
                  std::to_string(not_run) + " were not run (" + outcome_->incomplete +
                  "); rerun with --resume to complete the sweep";
    }
    writeComparison(c, o_.out);
    out_ << "comparison: " << (o_.out / "comparison.md").string() << " (" << n - failed << " of "
         << n << " points ok" << (incomplete ? ", PARTIAL" : "") << ")\n";
    if (incomplete) {
      err_ << "sweep: incomplete: " << outcome_->incomplete << "\n"
           << "sweep: " << failed << " of " << n
           << " points still to run (the same command with --resume runs only these):\n"
           << still;
      return kCommandIncomplete;
    }
    if (failed) {
      err_ << "sweep: " << failed << " of " << n << " points failed\n";
      if (slurm_) err_ << "sweep: still to run (--resume runs only these):\n" << still;
      return kCommandPointFailed;
    }
    return kCommandOk;
  }

  const SweepCommandOptions& o_;
  std::ostream& out_;
  std::ostream& err_;
  const bool slurm_;
  SweepPlan plan_;
  std::string scenario_;
  std::string title_ = "Sweep";
  std::string claim_;
  std::vector<RatioRange> paper_ranges_;
  std::vector<Metric> metrics_;
  std::vector<SweepPoint> points_;
  std::size_t baseline_ = 0;
  RunnerOptions ro_;
  std::size_t done_ = 0;
  std::vector<PointResult> results_;
  std::optional<SlurmSweepOutcome> outcome_;
};

}  // namespace

int runSweepCommand(const SweepCommandOptions& o, std::ostream& out, std::ostream& err) {
  try {
    return SweepCommand(o, out, err).run();
  } catch (const std::exception& e) {
    err << "sweep: " << e.what() << '\n';
    return kCommandBadInput;
  }
}

int runCompareCommand(const CompareCommandOptions& o, std::ostream& out, std::ostream& err) {
  try {
    if (o.reports.size() < 2) throw SweepError("compare needs two or more reports");
    if (!o.out.empty()) {
      if (const std::string p = output_file::outputFolderProblem(o.out); !p.empty()) {
        throw SweepError("--out '" + o.out + "': " + p);
      }
    }
    std::vector<std::string> names, errors;
    std::vector<std::optional<nlohmann::json>> reports;
    for (const std::string& r : o.reports) {
      std::filesystem::path p = r;
      if (std::filesystem::is_directory(p)) p /= "report.json";
      nlohmann::json j;
      try {
        j = config::readJsonFile(p, "run report");
      } catch (const config::JsonInputError& e) {
        throw SweepError(e.what());
      }
      if (!j.is_object() || j.value("report_format", "") != "gleanmer-run-report/1") {
        throw SweepError(p.string() + ": not a gleanmer-run-report/1 file");
      }
      std::string name = p.filename() == "report.json" && p.has_parent_path()
                             ? p.parent_path().filename().string()
                             : p.stem().string();
      if (name.empty() || name == ".") name = p.string();
      names.push_back(name);
      errors.emplace_back();
      reports.push_back(j);
    }
    Comparison c =
        compareReports(o.title, names, reports, errors, o.baseline, selectMetrics(o.metrics));
    // Runs made apart: their settings are the configuration values that differ.
    c.settings = differingSettings(reports);
    if (o.out.empty()) {
      out << comparisonMarkdown(c);
    } else {
      writeComparison(c, o.out);
      out << "comparison: " << (std::filesystem::path(o.out) / "comparison.md").string() << '\n';
    }
    return kCommandOk;
  } catch (const std::exception& e) {
    err << "compare: " << e.what() << '\n';
    return kCommandBadInput;
  }
}

namespace {
[[noreturn]] void finish(int rc) {
  if (rc == 0) throw CLI::Success();
  throw CLI::RuntimeError(rc);
}
}  // namespace

void addSweepCommand(CLI::App& app) {
  addSweepCommand(app, PointCheck{});
}

void addSweepCommand(CLI::App& app, PointCheck check_point) {
  auto o = std::make_shared<SweepCommandOptions>();
  o->check_point = std::move(check_point);
  CLI::App* sub = app.add_subcommand(
      "sweep",
      "run the cross product of --set key=v1,v2 options, each point its own process (N in "
      "parallel), and compare the points' reports");
  sub->add_option("--scenario", o->scenario, "scenario of every run (overrides the sweep file's)");
  sub->add_option("--file", o->file, "sweep file (power/sweeps/*.json)")->check(CLI::ExistingFile);
  sub->add_option("--zip", o->zips,
                  "linked axis key=value1,value2,...: every --zip key moves with the others, "
                  "value k with value k (same number of values), as one axis of the cross "
                  "product (e.g. --zip accel.cache.size_kb=8,16,44 --zip accel.cache.ways=2,4,11)");
  sub->add_option("--set", o->sets,
                  "axis key=value1,value2,... (repeatable; first varies slowest; a key of the "
                  "--file replaces that axis's values)");
  sub->add_option("--out", o->out, "output folder: one folder per point + comparison.*")
      ->capture_default_str();
  sub->add_option("--jobs,-j", o->jobs, "processes at once (default: number of cores)");
  sub->add_option("--baseline", o->baseline, "baseline point: index or key=value[,key=value]");
  sub->add_option("--config", o->configs, "configuration file passed to every run (repeatable)")
      ->check(CLI::ExistingFile);
  sub->add_option("--frames", o->frames,
                  "--frames N passed to every run (e.g. a few frames for a quick sweep)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-frame-cache", o->no_frame_cache,
                "--no-frame-cache passed to every run: each point renders its frames itself "
                "(by default the first point to need a frame renders it into the frame cache and "
                "the others read it)");
  sub->add_option("--metric", o->metrics,
                  "metric key to compare (repeatable; default: the sweep file's, else all but "
                  "the host's wall_seconds)");
  sub->add_option("--runner", o->runner,
                  "command template instead of '<this program> run --scenario {scenario} --out "
                  "{out}'; --set pairs go at {sets} or at the end");
  sub->add_flag("--dry-run", o->dry_run, "print the command of every point and stop");
  sub->add_flag("--quiet,-q", o->quiet, "no progress line per point");
  sub->add_flag("--resume", o->resume,
                "run only the points without a complete result of the same command (exit code "
                "0 and a report.json); the others are collected as they are");
  sub->add_option("--backend", o->backend,
                  "where the points run: local (processes on this machine) or slurm (one job "
                  "array; --out must be on a file system the cluster's nodes share)")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  auto* sl = o.get();
  const std::string g = "Slurm (--backend slurm)";
  sub->add_option("--partition", sl->slurm.partition, "Slurm partition (default: the cluster's)")
      ->group(g);
  sub->add_option("--time", sl->slurm.time_limit,
                  "time limit per task, Slurm syntax (minutes, MM:SS, HH:MM:SS, D-HH)")
      ->group(g);
  sub->add_option("--cpus-per-task", sl->slurm.cpus_per_task, "CPUs per task")
      ->check(CLI::Range(1u, 4096u))
      ->capture_default_str()
      ->group(g);
  sub->add_option("--mem", sl->slurm.mem, "memory per task (sbatch --mem, e.g. 2G)")->group(g);
  sub->add_option("--array-max", sl->slurm.array_max,
                  "at most N tasks at once (--array=...%N; default: no limit)")
      ->group(g);
  sub->add_option("--sbatch-args", sl->slurm.extra,
                  "more sbatch arguments, split on whitespace (write --sbatch-args=\"--qos=low\")")
      ->group(g);
  sub->add_option("--poll", sl->slurm.poll_seconds, "seconds between squeue polls")
      ->check(CLI::Range(0.05, 3600.0))
      ->capture_default_str()
      ->group(g);
  sub->add_option("--wait-timeout", sl->slurm.timeout_seconds,
                  "give up waiting after S seconds: scancel the job, list the points still to run")
      ->check(CLI::Range(1.0, 1e9))
      ->capture_default_str()
      ->group(g);
  sub->callback([o] {
    // --sbatch-args values are whitespace-separated argument lists.
    std::vector<std::string> words;
    for (const std::string& v : o->slurm.extra)
      for (const std::string& w : splitWords(v))
        words.push_back(w);
    o->slurm.extra = words;
    finish(runSweepCommand(*o, std::cout, std::cerr));
  });
}

void addCompareCommand(CLI::App& app) {
  auto o = std::make_shared<CompareCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "compare", "put two or more run reports side by side with ratios to a baseline");
  sub->add_option("reports", o->reports, "report.json files or run folders")->required();
  sub->add_option("--baseline", o->baseline, "index of the baseline report (default 0)");
  sub->add_option("--out", o->out, "write comparison.md/json/svg/html and pareto.svg here instead of printing");
  sub->add_option("--metric", o->metrics,
                  "metric key to compare (repeatable; default: all but the host's wall_seconds)");
  sub->add_option("--title", o->title, "title of the comparison");
  sub->callback([o] { finish(runCompareCommand(*o, std::cout, std::cerr)); });
}

}  // namespace gleanmer::apps
