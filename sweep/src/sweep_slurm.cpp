#include "gleanmer/sweep/sweep_slurm.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include "gleanmer/output_file/output_file.h"

extern char** environ;

namespace gleanmer::sweep {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Captured {
  int code = -1;  // exit code; -1 when it could not start or was killed
  std::string output;
  bool timed_out = false;
  bool ok() const { return code == 0 && !timed_out; }
  // The last non-empty line: where sbatch, squeue and scancel put their final error.
  std::string lastLine() const {
    if (timed_out) return "no answer within the command timeout";
    std::istringstream is(output);
    std::string last;
    for (std::string l; std::getline(is, l);)
      if (!l.empty()) last = l;
    return last.empty() ? "exit code " + std::to_string(code) : last;
  }
};

// Runs argv (PATH search) with stdout+stderr captured, killing it after timeout_s.
Captured capture(const std::vector<std::string>& argv, double timeout_s) {
  Captured c;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    c.output = std::string("pipe: ") + std::strerror(errno);
    return c;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    c.output = "cannot start " + argv[0] + ": " + std::strerror(rc);
    return c;
  }
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  char buf[4096];
  while (true) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      ::kill(pid, SIGKILL);  // our own child, by its pid
      c.timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int n = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) continue;
    const ssize_t got = ::read(fds[0], buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    c.output.append(buf, static_cast<std::size_t>(got));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!c.timed_out && WIFEXITED(status)) c.code = WEXITSTATUS(status);
  return c;
}

std::string joinWords(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv)
    s += (s.empty() ? "" : " ") + a;
  return s;
}

void writeFile(const std::filesystem::path& file, const std::string& text) {
  try {
    output_file::OutputFile::writeFile(file.string(), text);
  } catch (const output_file::OutputFileError& e) {
    throw SweepError(e.what());
  }
}

bool terminalState(const std::string& s) {
  static const char* const kDone[] = {"COMPLETED",     "CANCELLED",    "FAILED",    "TIMEOUT",
                                      "NODE_FAIL",     "PREEMPTED",    "BOOT_FAIL", "DEADLINE",
                                      "OUT_OF_MEMORY", "SPECIAL_EXIT", "REVOKED"};
  // squeue may print "CANCELLED by 0".
  const std::string head = s.substr(0, s.find(' '));
  return std::any_of(std::begin(kDone), std::end(kDone), [&](const char* d) { return head == d; });
}

struct TaskState {
  std::string state;
  std::string reason;
};

// Lines "K|STATE|REASON" of `squeue -r -o %K|%T|%r`.
std::map<std::size_t, TaskState> parseSqueue(const std::string& text) {
  std::map<std::size_t, TaskState> out;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) {
    const auto a = line.find('|');
    if (a == std::string::npos) continue;
    const auto b = line.find('|', a + 1);
    TaskState t;
    t.state = line.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
    if (b != std::string::npos) t.reason = line.substr(b + 1);
    try {
      for (std::size_t i : parseArrayIndices(line.substr(0, a)))
        out[i] = t;
    } catch (const SweepError&) {
      // not an array line (e.g. "N/A"): ignore
    }
  }
  return out;
}

bool validPathText(const std::string& s) {
  return s.find('\t') == std::string::npos && s.find('\n') == std::string::npos;
}

}  // namespace

std::string arraySpec(const std::vector<std::size_t>& indices, unsigned max) {
  std::vector<std::size_t> v = indices;
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  std::string s;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1)
      ++j;
    if (!s.empty()) s += ',';
    s += std::to_string(v[i]);
    if (j > i) {
      s += '-';
      s += std::to_string(v[j]);
    }
    i = j + 1;
  }
  if (max > 0) {
    s += '%';
    s += std::to_string(max);
  }
  return s;
}

std::vector<std::size_t> parseArrayIndices(const std::string& text) {
  std::string t = text;
  t = t.substr(0, t.find('%'));
  if (!t.empty() && t.front() == '[') t.erase(0, 1);
  if (!t.empty() && t.back() == ']') t.pop_back();
  std::vector<std::size_t> out;
  auto number = [&](const std::string& s) {
    if (s.empty() || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
      throw SweepError("bad Slurm array index list '" + text + "'");
    return static_cast<std::size_t>(std::stoull(s));
  };
  std::size_t start = 0;
  while (start <= t.size()) {
    const auto comma = t.find(',', start);
    const std::string item =
        t.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto dash = item.find('-');
    if (dash == std::string::npos) {
      out.push_back(number(item));
    } else {
      const std::size_t a = number(item.substr(0, dash)), b = number(item.substr(dash + 1));
      if (b < a || b - a > 1000000) throw SweepError("bad Slurm array range '" + text + "'");
      for (std::size_t i = a; i <= b; ++i)
        out.push_back(i);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<std::string> sbatchCommand(const SlurmOptions& o, const std::string& array,
                                       const std::filesystem::path& slurm_dir,
                                       const std::filesystem::path& workdir) {
  std::vector<std::string> a = {"sbatch",
                                "--parsable",
                                "--job-name=" + o.job_name,
                                "--array=" + array,
                                "--output=" + (slurm_dir / "%A_%a.log").string(),
                                "--chdir=" + workdir.string()};
  if (!o.partition.empty()) a.push_back("--partition=" + o.partition);
  if (!o.time_limit.empty()) a.push_back("--time=" + o.time_limit);
  if (o.cpus_per_task > 0) a.push_back("--cpus-per-task=" + std::to_string(o.cpus_per_task));
  if (!o.mem.empty()) a.push_back("--mem=" + o.mem);
  a.insert(a.end(), o.extra.begin(), o.extra.end());
  return a;
}

std::string taskScript(const std::filesystem::path& plan) {
  (void)plan;  // passed as $1 by sbatch, so the script does not depend on quoting a path
  return R"SH(#!/bin/bash
# Gleanmer sweep task (power/src/sweep_slurm.cpp, docs/sweeps.md): runs the point of plan line
# SLURM_ARRAY_TASK_ID + 1 exactly as the local backend does, in the submit directory.
#   usage (by sbatch): task.sh PLAN
set -u
plan=${1:?usage: task.sh PLAN}
i=${SLURM_ARRAY_TASK_ID:?not a Slurm array task}
line=$(sed -n "$((i + 1))p" "$plan")
IFS=$'\t' read -r index config dir <<<"$line"
if [ "${index:-}" != "$i" ] || [ -z "${dir:-}" ] || [ ! -f "${config:-}" ]; then
  echo "task $i: no valid line for point $i in $plan" >&2
  exit 120
fi
# Idempotent: a point that already ended with exit code 0 and a report is not run again.
if [ "$(cat "$dir/exit_code" 2>/dev/null)" = 0 ] && [ -s "$dir/report.json" ]; then
  echo "task $i: $dir has a complete report, skipped"
  exit 0
fi
rm -f "$dir/report.json" "$dir/exit_code"
if ! mapfile -d '' -t argv <"$dir/argv" || [ ${#argv[@]} -eq 0 ]; then
  echo "task $i: cannot read $dir/argv" >&2
  exit 120
fi
echo "task $i on $(hostname): ${argv[*]}"
"${argv[@]}" </dev/null >"$dir/run.log" 2>&1
rc=$?
echo "$rc" >"$dir/exit_code.tmp" && mv -f "$dir/exit_code.tmp" "$dir/exit_code"
echo "task $i: exit code $rc"
exit "$rc"
)SH";
}

namespace {

// One Slurm sweep as named steps: select the points (the complete ones are collected, not run),
// prepare the folder (plan, argv files, task script), submit the job array, wait for its tasks,
// then account for the tasks that ended without a result.
class SlurmSweep {
 public:
  SlurmSweep(const std::vector<SweepPoint>& points, const RunnerOptions& ro, const SlurmOptions& so,
             const std::function<void(const PointResult&)>& on_done, std::ostream& log)
      : points_(points), ro_(ro), so_(so), on_done_(on_done), log_(log) {}

  SlurmSweepOutcome run(const std::vector<std::size_t>& run) {
    selectPoints(run);
    prepareFolder();
    refuseConcurrentSubmission();
    writePlan();
    if (todo_.empty()) return std::move(out_);
    submit();
    waitForTasks();
    if (out_.incomplete.empty()) waitForLateExitCodes();
    accountForUnfinished();
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (!out_.results[i].ok()) out_.to_run.push_back(i);
    }
    return std::move(out_);
  }

 private:
  void selectPoints(const std::vector<std::size_t>& run) {
    out_.results.resize(points_.size());
    std::vector<bool> submitted(points_.size(), false);
    for (std::size_t i : run) {
      if (i >= points_.size()) throw SweepError("runSlurmSweep: point index out of range");
      submitted[i] = true;
    }
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (submitted[i]) {
        todo_.push_back(i);
      } else {
        out_.results[i] = collectPoint(ro_, points_[i]);
        out_.results[i].skipped = true;
      }
    }
    if (on_done_) {
      for (const PointResult& r : out_.results)
        if (r.skipped) on_done_(r);
    }
  }

  void prepareFolder() {
    workdir_ = std::filesystem::current_path();
    out_abs_ = std::filesystem::absolute(ro_.out_dir).lexically_normal();
    slurm_dir_ = out_abs_ / "slurm";
    if (!validPathText(out_abs_.string()) || !validPathText(workdir_.string())) {
      throw SweepError("the output folder " + out_abs_.string() +
                       " contains a tab or newline, which the plan file cannot hold");
    }
    std::error_code ec;
    std::filesystem::create_directories(slurm_dir_, ec);
    if (ec) throw SweepError("cannot create " + slurm_dir_.string() + ": " + ec.message());
  }

  // Never run two submissions of the same sweep at once: their tasks would share folders.
  void refuseConcurrentSubmission() const {
    std::ifstream in{jobFile()};
    if (!in) return;
    std::string old;
    in >> old;
    if (old.empty()) return;
    const Captured q =
        capture({"squeue", "-h", "-j", old, "-o", "%T"}, so_.command_timeout_seconds);
    if (q.ok() && !q.output.empty()) {
      throw SweepError("job " + old + " of an earlier submission of this sweep is still queued " +
                       "or running: wait for it to end or scancel " + old);
    }
    if (!q.ok() && q.output.find("Invalid job id") == std::string::npos) {
      throw SweepError("cannot ask Slurm about job " + old +
                       " of an earlier submission: " + q.lastLine());
    }
  }

  // The plan: every point (line i = array task i), then the files of the points to run.
  void writePlan() {
    std::string plan;
    for (const SweepPoint& p : points_) {
      const auto dir = out_abs_ / p.name;
      plan +=
          std::to_string(p.index) + "\t" + (dir / kPointFile).string() + "\t" + dir.string() + "\n";
    }
    plan_file_ = slurm_dir_ / "plan.tsv";
    writeFile(plan_file_, plan);
    for (std::size_t i : todo_) {
      preparePoint(ro_, points_[i]);
      std::string argv;
      for (const std::string& a : pointCommand(ro_, points_[i])) {
        argv += a;
        argv.push_back('\0');
      }
      writeFile(out_abs_ / points_[i].name / "argv", argv);
    }
    script_ = slurm_dir_ / "task.sh";
    writeFile(script_, taskScript(plan_file_));
    std::filesystem::permissions(
        script_, std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                     std::filesystem::perms::group_exec | std::filesystem::perms::others_read |
                     std::filesystem::perms::others_exec);
  }

  void submit() {
    out_.array = arraySpec(todo_, so_.array_max);
    std::vector<std::string> sbatch = sbatchCommand(so_, out_.array, slurm_dir_, workdir_);
    sbatch.push_back(script_.string());
    sbatch.push_back(plan_file_.string());
    const Captured sub = capture(sbatch, so_.command_timeout_seconds);
    if (sub.ok()) {
      std::istringstream is(sub.output);
      std::string line;
      while (std::getline(is, line)) {  // the last line: "<id>" or "<id>;<cluster>"
        if (!line.empty()) id_ = line.substr(0, line.find(';'));
      }
    }
    if (!sub.ok() || id_.empty() ||
        !std::all_of(id_.begin(), id_.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      throw SweepError("sbatch did not accept the job array (" + joinWords(sbatch) +
                       "): " + sub.lastLine());
    }
    out_.job_id = id_;
    writeFile(jobFile(), id_ + "\n");
    log_ << "slurm: submitted job " << id_ << " (" << todo_.size()
         << " tasks, --array=" << out_.array << ")\n";
    reported_.assign(points_.size(), false);
    left_ = todo_.size();
  }

  // Newly finished points (exit_code written by task.sh) are reported as they appear; squeue
  // says when every task has ended.
  void waitForTasks() {
    const auto t0 = Clock::now();
    bool failing = false;  // squeue has been failing since failing_since
    Clock::time_point failing_since = t0;
    const auto poll = std::chrono::duration<double>(std::max(0.05, so_.poll_seconds));
    while (true) {
      harvest();
      if (left_ == 0) break;
      const Captured q = capture({"squeue", "-h", "-r", "-t", "all", "-j", id_, "-o", "%K|%T|%r"},
                                 so_.command_timeout_seconds);
      if (q.ok()) {
        failing = false;
        states_ = parseSqueue(q.output);
        const bool active = std::any_of(states_.begin(), states_.end(), [](const auto& s) {
          return !terminalState(s.second.state);
        });
        if (!active) break;
      } else if (q.output.find("Invalid job id") != std::string::npos) {
        break;  // the job ended long enough ago that Slurm forgot it
      } else {
        if (!failing) failing_since = Clock::now();
        failing = true;
        if (secondsSince(failing_since) >= so_.lost_after_seconds) {
          std::ostringstream why;
          why << "lost contact with the Slurm controller for "
              << std::lround(so_.lost_after_seconds) << " s (squeue: " << q.lastLine() << "); job "
              << id_ << " is in an unknown state";
          out_.incomplete = why.str();
          break;
        }
      }
      if (secondsSince(t0) >= so_.timeout_seconds) {
        cancelAfterTimeout();
        break;
      }
      std::this_thread::sleep_for(poll);
    }
  }

  void cancelAfterTimeout() {
    const Captured c = capture({"scancel", id_}, so_.command_timeout_seconds);
    std::ostringstream why;
    why << "gave up waiting after " << std::lround(so_.timeout_seconds) << " s (--wait-timeout); "
        << (c.ok() ? "cancelled job " + id_ : "scancel " + id_ + " failed: " + c.lastLine());
    out_.incomplete = why.str();
  }

  // A task that squeue says has ended wrote its exit_code first; on a network file system the
  // file may show up a moment later.
  void waitForLateExitCodes() {
    const auto grace = Clock::now();
    while (left_ > 0 && secondsSince(grace) < 5) {
      bool waiting = false;
      for (std::size_t i : todo_) {
        const auto it = states_.find(i);
        const std::string s = it == states_.end() ? "" : it->second.state;
        waiting = waiting || (!reported_[i] && (s == "COMPLETED" || s == "FAILED"));
      }
      if (!waiting) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      harvest();
    }
  }

  // The submitted points without a result: collected as they are; the ones not run get the
  // Slurm state and both logs, and make the sweep incomplete.
  void accountForUnfinished() {
    std::size_t not_run = 0;
    std::map<std::string, std::size_t> ended;  // Slurm state -> tasks that ended in it unfinished
    for (std::size_t i : todo_) {
      if (reported_[i]) continue;
      PointResult r = collectPoint(ro_, points_[i]);
      if (r.not_run) {
        const auto it = states_.find(i);
        // An array element cancelled while still pending inside the array's meta job leaves no
        // record at all (squeue -t all no longer lists it); so does a job Slurm has purged.
        ++ended[it == states_.end() ? "no longer queued" : it->second.state];
        r.error = notRunReason(i);
        ++not_run;
        r.log_tail =
            lastLines(r.dir / "run.log", so_.log_lines) + lastLines(taskLog(i), so_.log_lines);
      }
      report(i, std::move(r));
    }
    if (out_.incomplete.empty() && not_run > 0) {
      std::string how;
      for (const auto& [state, n] : ended)
        how += (how.empty() ? "" : ", ") + std::to_string(n) + " " + state;
      out_.incomplete = std::to_string(not_run) + " of " + std::to_string(todo_.size()) +
                        " tasks of job " + id_ + " ended before their point finished (" + how + ")";
    }
  }

  std::string notRunReason(std::size_t i) const {
    const std::string task = "Slurm task " + id_ + "_" + std::to_string(i);
    const auto it = states_.find(i);
    if (it == states_.end()) {
      return "not run: " + (out_.incomplete.empty()
                                ? task + " is no longer in the queue (cancelled while pending?)"
                                : std::string("the wait ended early"));
    }
    std::string error = "not run: " + task + " " + it->second.state;
    if (!it->second.reason.empty() && it->second.reason != "None") {
      error += " (" + it->second.reason + ")";
    }
    return error;
  }

  void harvest() {
    for (std::size_t i : todo_) {
      if (!reported_[i] && std::filesystem::exists(out_abs_ / points_[i].name / kExitCodeFile)) {
        report(i, collectPoint(ro_, points_[i]));
      }
    }
  }

  void report(std::size_t i, PointResult r) {
    if (!r.ok() && r.log_tail.empty()) {
      r.log_tail = lastLines(r.dir / "run.log", so_.log_lines);
      if (r.log_tail.empty()) r.log_tail = lastLines(taskLog(i), so_.log_lines);
    }
    out_.results[i] = std::move(r);
    reported_[i] = true;
    --left_;
    if (on_done_) on_done_(out_.results[i]);
  }

  std::filesystem::path jobFile() const { return slurm_dir_ / "job_id"; }
  std::filesystem::path taskLog(std::size_t i) const {
    return slurm_dir_ / (id_ + "_" + std::to_string(i) + ".log");
  }

  const std::vector<SweepPoint>& points_;
  const RunnerOptions& ro_;
  const SlurmOptions& so_;
  const std::function<void(const PointResult&)>& on_done_;
  std::ostream& log_;
  SlurmSweepOutcome out_;
  std::vector<std::size_t> todo_;
  std::filesystem::path workdir_, out_abs_, slurm_dir_, plan_file_, script_;
  std::string id_;
  std::map<std::size_t, TaskState> states_;
  std::vector<bool> reported_;
  std::size_t left_ = 0;
};

}  // namespace

SlurmSweepOutcome runSlurmSweep(const std::vector<SweepPoint>& points,
                                const std::vector<std::size_t>& run, const RunnerOptions& ro,
                                const SlurmOptions& so,
                                const std::function<void(const PointResult&)>& on_done,
                                std::ostream& log) {
  return SlurmSweep(points, ro, so, on_done, log).run(run);
}

}  // namespace gleanmer::sweep
