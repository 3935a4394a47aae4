#pragma once
// The Slurm backend of a sweep (docs/sweeps.md, decision 0055): the same points and the same
// per-point command as the local backend (runSweep), run as the tasks of ONE Slurm job array.
//
//   <out>/slurm/plan.tsv  one line per point, line i = array task i:
//                         "<i>\t<point.json (the effective configuration)>\t<point folder>"
//   <out>/slurm/task.sh   the array's batch script: reads its plan line and runs the point's
//                         argv (<point>/argv, NUL-separated) in the submit directory, stdout and
//                         stderr to <point>/run.log, then writes <point>/exit_code; a point that
//                         already has exit_code 0 and a report.json is skipped (idempotent)
//   <out>/slurm/job_id    the job id of the last submission
//   <out>/slurm/<job>_<task>.log  Slurm's own output of each task
//
// The driver submits with `sbatch --parsable --array=<indices>[%MAX]` and waits by polling
// `squeue` (never `sbatch --wait`), every command with a timeout, and the whole wait too.
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "gleanmer/sweep/sweep.h"

namespace gleanmer::sweep {

struct SlurmOptions {
  std::string partition;           // --partition; empty = the cluster's default
  std::string time_limit;          // --time per task (Slurm syntax, "10", "00:30:00"); empty
  unsigned cpus_per_task = 1;      // --cpus-per-task
  std::string mem;                 // --mem per task ("2G"); empty = the cluster's default
  unsigned array_max = 0;          // at most this many tasks at once (%MAX); 0 = no limit
  std::vector<std::string> extra;  // more sbatch arguments, passed as they are
  std::string job_name = "gleanmer-sweep";
  double poll_seconds = 1;              // squeue every this often
  double timeout_seconds = 86400;       // give up (and scancel) after waiting this long
  double lost_after_seconds = 60;       // squeue failing for this long = the cluster is gone
  double command_timeout_seconds = 60;  // each sbatch / squeue / scancel call
  std::size_t log_lines = 5;            // lines of log reported per failed point
};

// How a Slurm sweep ended. `results` are in plan order for every point; points that were not
// submitted (complete from an earlier run) have skipped = true.
struct SlurmSweepOutcome {
  std::vector<PointResult> results;
  std::string job_id;               // empty when nothing was submitted
  std::string array;                // the --array value submitted ("0-15%4")
  std::string incomplete;           // why the wait ended early (cancelled, timeout, cluster lost);
                                    // empty when every submitted task ended
  std::vector<std::size_t> to_run;  // indices still to run: failed or not run (plan order)
  bool complete() const { return incomplete.empty() && to_run.empty(); }
};

// The --array value for the indices (sorted, unique): runs become ranges ("0-3,7,9-12"), then
// "%max" when max > 0.
std::string arraySpec(const std::vector<std::size_t>& indices, unsigned max);
// Parses a Slurm task-id list as squeue/scontrol print it ("3", "4-15%2", "1,5-7").
std::vector<std::size_t> parseArrayIndices(const std::string& text);
// The sbatch argv (without the script): --parsable --array ... and the options.
std::vector<std::string> sbatchCommand(const SlurmOptions& options, const std::string& array,
                                       const std::filesystem::path& slurm_dir,
                                       const std::filesystem::path& workdir);
// The batch script every task runs (task.sh).
std::string taskScript(const std::filesystem::path& plan);

// Writes the plan, submits the points in `run` (indices into points; the others must be
// complete and are collected as skipped), waits and collects. `log` gets one line per event
// (submission, each point as it finishes, the end). Throws SweepError when the plan cannot be
// written or sbatch refuses the job; a wait that ends early is reported in the outcome.
SlurmSweepOutcome runSlurmSweep(const std::vector<SweepPoint>& points,
                                const std::vector<std::size_t>& run, const RunnerOptions& runner,
                                const SlurmOptions& options,
                                const std::function<void(const PointResult&)>& on_done,
                                std::ostream& log);

}  // namespace gleanmer::sweep
