#pragma once
// Command-line hooks for gleanmer-vp (and any CLI11 tool): `sweep` and `compare` subcommands
// (docs/power.md "Sweeps and comparisons").
//
//   gleanmer-vp sweep [--scenario S] [--file power/sweeps/X.json] [--set key=v1,v2]...
//                     [--out DIR] [--jobs N] [--baseline INDEX|key=value,...] [--config F]...
//                     [--no-frame-cache] [--metric KEY]... [--runner "CMD ARG... {out} {scenario} {sets}"] [--dry-run]
//                     [--resume] [--backend local|slurm] [--partition P] [--time T]
//                     [--cpus-per-task N] [--mem M] [--array-max N] [--sbatch-args "..."]
//                     [--poll S] [--wait-timeout S]   (docs/sweeps.md)
//   gleanmer-vp compare REPORT... [--baseline INDEX] [--out DIR] [--metric KEY]...
//
// Register with addSweepCommand(app) / addCompareCommand(app) before app.parse(). The subcommand
// runs from its CLI11 callback during parse() and ends parsing by throwing CLI::Success (exit 0)
// or CLI::RuntimeError(code) (1: some sweep point failed, results still written; 2: the sweep is
// incomplete (Slurm job cancelled, wait timed out, cluster lost), the points still to run are
// listed and --resume runs them; 120: bad input, one-line message on stderr): the caller's usual
// `catch (const CLI::ParseError& e) { return app.exit(e); }` turns them into the exit code.
// runSweepCommand/runCompareCommand are the same commands without CLI11.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "gleanmer/sweep/sweep_slurm.h"

namespace CLI {
class App;
}

namespace gleanmer::apps {

inline constexpr int kCommandOk = 0;
inline constexpr int kCommandPointFailed = 1;
inline constexpr int kCommandIncomplete = 2;  // points still to run: rerun with --resume
inline constexpr int kCommandBadInput = 120;  // as gleanmer-vp's bad-input exit code

// Checks one point's configuration (--config files, then the point's key=value settings) as the
// runner would before running it: the problem's message, or "" when it would run. Only used with
// the default runner (this program's own run).
using PointCheck = std::function<std::string(const std::vector<std::string>& config_files,
                                             const std::vector<std::string>& settings)>;

struct SweepCommandOptions {
  std::string scenario;           // overrides the sweep file's scenario
  std::vector<std::string> sets;  // "key=v1,v2" axes, after the file's (or replacing its axis)
  std::vector<std::string> zips;  // "key=v1,v2" axes linked to each other (one dimension)
  std::string file;               // sweep file (power/sweeps/*.json)
  std::filesystem::path out = "sweep";
  unsigned jobs = 0;                 // 0 = number of cores
  std::string baseline;              // point index or key=value selector; default: file's, else 0
  std::string runner;                // argv template split on whitespace; default: this program
  std::vector<std::string> configs;  // --config files passed to every run
  int frames = -1;                   // --frames N passed to every run (-1: the runs' default)
  bool no_frame_cache = false;       // --no-frame-cache passed to every run
  std::vector<std::string> metrics;  // metric keys; default: file's, else all
  bool dry_run = false;              // print the commands only
  bool quiet = false;                // no per-point progress lines
  bool resume = false;               // skip points with a complete result of the same command
  std::string backend = "local";     // "local" (runSweep) or "slurm" (runSlurmSweep)
  sweep::SlurmOptions slurm;         // --backend slurm only
  PointCheck check_point;            // empty: the points are not checked before they run
};

struct CompareCommandOptions {
  std::vector<std::string> reports;  // report.json files or folders containing one
  std::size_t baseline = 0;
  std::string out;  // folder for comparison.*; empty: Markdown to `out`
  std::vector<std::string> metrics;
  std::string title = "Comparison";
};

// {<this executable>, "run", "--scenario", "{scenario}", "--out", "{out}"}
std::vector<std::string> defaultRunnerCommand();
// The words of a --runner option (split at white space), or defaultRunnerCommand() when empty.
std::vector<std::string> runnerCommand(const std::string& runner);
// A text split at white space.
std::vector<std::string> splitWords(const std::string& s);

int runSweepCommand(const SweepCommandOptions& options, std::ostream& out, std::ostream& err);
int runCompareCommand(const CompareCommandOptions& options, std::ostream& out, std::ostream& err);

void addSweepCommand(CLI::App& app);
// As above, checking every point with `check_point` before any point runs.
void addSweepCommand(CLI::App& app, PointCheck check_point);
void addCompareCommand(CLI::App& app);

}  // namespace gleanmer::apps
