#pragma once
// Sweeps (docs/power.md "Sweeps and comparisons"): a SweepPlan is the cross product of
// `--set key=v1,v2` options in a deterministic order (the first option varies slowest); each point
// runs as its own process from a command template, N in parallel, and writes its report.json into
// its own folder named from its settings.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gleanmer::sweep {

class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Setting {
  std::string key;
  std::string value;
  bool operator==(const Setting&) const = default;
};

struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
  // Linked (zip) to the axis before it: the two move together, value k with value k, instead of
  // forming a cross product (same number of values).
  bool linked = false;
};

struct SweepPoint {
  std::size_t index = 0;
  std::vector<Setting> settings;  // one per axis, in axis order
  std::string name;               // folder name
};

// Parses "key=v1,v2,...". Keys are [A-Za-z0-9_.-]+; values are non-empty, unique within the option
// (unless `linked`: a --zip axis) and contain no comma. Throws SweepError quoting the option.
SweepAxis parseSetOption(const std::string& option, bool linked = false);

class SweepPlan {
 public:
  void addAxis(SweepAxis axis);  // throws SweepError on a repeated key or no values
  void addSetOption(const std::string& option) { addAxis(parseSetOption(option)); }
  // An axis whose key is already in the plan replaces that axis's values in place (a --set over
  // a sweep file's axis); a new key is added as addAxis does. Returns true if it replaced one.
  bool setAxis(SweepAxis axis);
  // Linked axes (--zip): the first starts a new dimension, the others move with it.
  void addLinkedAxes(std::vector<SweepAxis> axes);
  const std::vector<SweepAxis>& axes() const { return axes_; }
  std::size_t size() const;  // number of points (1 for an empty plan: the default config)
  // Cross product of the dimensions (an axis and the axes linked to it), first slowest. Throws SweepError if two points get the same name.
  std::vector<SweepPoint> points() const;
  // "accel.cache.size_kb-0__accel.regression.batch-16"; characters outside [A-Za-z0-9._-] in
  // values become '_'; an empty setting list is "default".
  static std::string pointName(const std::vector<Setting>& settings);

 private:
  std::vector<SweepAxis> axes_;
};

// A ready-made sweep file (power/sweeps/*.json, format "gleanmer-sweep/1").
struct SweepFile {
  std::string path;
  std::string name;
  std::string description;
  std::string scenario;
  SweepPlan plan;
  std::vector<Setting> baseline;     // selects the baseline point; empty = the first point
  std::vector<std::string> metrics;  // metric keys (comparison.h); empty = all
  nlohmann::json requires_keys = nlohmann::json::object();   // config key -> what it means
  nlohmann::json paper = nlohmann::json::object();           // the paper's claim, for docs
  static SweepFile load(const std::filesystem::path& file);  // throws TableError
};

// Index of the point whose settings include all of `selector` (key=value pairs).
// Throws SweepError when none or several match.
std::size_t findPoint(const std::vector<SweepPoint>& points, const std::vector<Setting>& selector);
// Parses "k=v,k2=v2" into settings (each value single). Throws SweepError.
std::vector<Setting> parseSelector(const std::string& text);

struct RunnerOptions {
  // argv template. Placeholders in any argument: {out} (the point's folder), {scenario},
  // {name} (the point's name). The settings become "--set key=value" pairs, inserted where an
  // argument is exactly "{sets}", else appended at the end.
  std::vector<std::string> command;
  std::filesystem::path out_dir;
  std::string scenario;
  unsigned jobs = 0;  // processes at once; 0 = the number of cores
};

struct PointResult {
  SweepPoint point;
  std::filesystem::path dir;
  std::vector<std::string> argv;
  int exit_code = -1;  // 128 + signal if killed
  std::optional<nlohmann::json> report;
  std::string error;     // empty when the point succeeded
  bool skipped = false;  // --resume: complete from an earlier run, not run again
  bool not_run = false;  // the process never ended (cancelled, timed out, cluster lost)
  std::string log_tail;  // last lines of run.log (or the scheduler's log) of a failed point
  bool ok() const { return error.empty(); }
};

// The argv of one point.
std::vector<std::string> pointCommand(const RunnerOptions& options, const SweepPoint& point);

// Files of one point, in <out_dir>/<name>/ (docs/sweeps.md), written by every backend:
//   point.json  the point's effective configuration: scenario, settings, the --config files and
//               the exact argv (format "gleanmer-sweep-point/1"), written before the run;
//   exit_code   the process's exit code, written when it ended (absent: it never ended);
//   run.log     its stdout and stderr; report.json: its report.
inline constexpr const char* kPointFile = "point.json";
inline constexpr const char* kExitCodeFile = "exit_code";
nlohmann::ordered_json pointJson(const RunnerOptions& options, const SweepPoint& point);
// Creates the folder, removes a stale report.json and exit_code, writes point.json.
void preparePoint(const RunnerOptions& options, const SweepPoint& point);
// True when the point has a complete result of this very command: point.json with the same
// argv, exit_code 0 and a report.json that parses as a JSON object.
bool pointComplete(const RunnerOptions& options, const SweepPoint& point);
// The result as the files say: the exit code from exit_code (absent: not_run), the report from
// report.json; error set as runSweep sets it.
PointResult collectPoint(const RunnerOptions& options, const SweepPoint& point);
// The last `lines` lines of a text file ("" when it cannot be read).
std::string lastLines(const std::filesystem::path& file, std::size_t lines);

// Runs every point as its own process (stdout and stderr to <dir>/run.log), at most `jobs` at a
// time, and collects <dir>/report.json (the local backend; sweep_slurm.h is the Slurm one). Results
// are in plan order whatever the completion order. `on_done` is called (from the calling thread) as
// each point finishes.
std::vector<PointResult> runSweep(const std::vector<SweepPoint>& points,
                                  const RunnerOptions& options,
                                  const std::function<void(const PointResult&)>& on_done = {});

}  // namespace gleanmer::sweep
