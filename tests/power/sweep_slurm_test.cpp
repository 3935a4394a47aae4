// The Slurm backend of a sweep (sweep_slurm.h) against fake sbatch/squeue/scancel commands
// (tests/power/fake_slurm/: task states in files, the tasks run one after the other in the
// background through the real task.sh), so the driver is tested on machines without Slurm; the
// real one-node cluster is tests/slurm/sweep_slurm_test.sh. Points run the fake runner.
#include "gleanmer/sweep/sweep_slurm.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <sstream>

#include "gleanmer/apps/sweep_commands.h"
#include "gleanmer/sweep/comparison.h"
#include "test_util.h"

namespace gleanmer::power {
namespace {

using namespace gleanmer::sweep;
using namespace gleanmer::apps;

const std::string kFake = GLEANMER_FAKE_RUNNER;
const std::string kFakeSlurm = GLEANMER_FAKE_SLURM_DIR;

// PATH with the fake Slurm commands first, their state in `dir`/slurm-state; restored and the
// FAKE_* knobs cleared at the end of the test.
class FakeSlurm : public ::testing::Test {
 protected:
  void SetUp() override {
    old_path_ = ::getenv("PATH") ? ::getenv("PATH") : "";
    dir_ = testing::scratchDir("fs");
    ::setenv("PATH", (kFakeSlurm + ":" + old_path_).c_str(), 1);
    ::setenv("FAKE_SLURM_DIR", (dir_ / "slurm-state").c_str(), 1);
  }
  void TearDown() override {
    ::setenv("PATH", old_path_.c_str(), 1);
    for (const char* v : {"FAKE_SLURM_DIR", "FAKE_SBATCH_REFUSE", "FAKE_SLURM_CANCEL",
                          "FAKE_SLURM_CANCEL_PENDING", "FAKE_SLURM_HOLD", "FAKE_SQUEUE_DOWN"})
      ::unsetenv(v);
  }
  RunnerOptions runner(const std::string& out) const {
    RunnerOptions o;
    o.command = {kFake, "--scenario", "{scenario}", "--out", "{out}"};
    o.out_dir = dir_ / out;
    o.scenario = "room";
    o.jobs = 2;
    return o;
  }
  static SlurmOptions fast() {
    SlurmOptions s;
    s.poll_seconds = 0.05;
    s.timeout_seconds = 60;
    s.command_timeout_seconds = 10;
    return s;
  }
  static std::vector<SweepPoint> fourPoints() {
    SweepPlan p;
    p.addSetOption("accel.cache.size_kb=0,44");
    p.addSetOption("accel.regression.batch=1,16");
    return p.points();
  }
  static std::vector<std::size_t> all(std::size_t n) {
    std::vector<std::size_t> v;
    for (std::size_t i = 0; i < n; ++i)
      v.push_back(i);
    return v;
  }
  std::filesystem::path dir_;
  std::string old_path_;
};

TEST(SlurmArray, SpecsAndIndexLists) {
  EXPECT_EQ(arraySpec({0, 1, 2, 3}, 0), "0-3");
  EXPECT_EQ(arraySpec({9, 0, 1, 3, 7, 8, 3}, 4), "0-1,3,7-9%4");
  EXPECT_EQ(arraySpec({5}, 0), "5");
  EXPECT_EQ(parseArrayIndices("4-6%2"), (std::vector<std::size_t>{4, 5, 6}));
  EXPECT_EQ(parseArrayIndices("[1,5-7]"), (std::vector<std::size_t>{1, 5, 6, 7}));
  EXPECT_EQ(parseArrayIndices("3"), (std::vector<std::size_t>{3}));
  EXPECT_THROW(parseArrayIndices("N/A"), SweepError);
  EXPECT_THROW(parseArrayIndices("7-3"), SweepError);
}

TEST(SlurmArray, SbatchCommandCarriesEveryOption) {
  SlurmOptions s;
  s.partition = "arch";
  s.time_limit = "30";
  s.cpus_per_task = 2;
  s.mem = "2G";
  s.extra = {"--qos=low", "--account=x"};
  const auto a = sbatchCommand(s, "0-3%2", "/o/slurm", "/w");
  const std::vector<std::string> want = {"sbatch",
                                         "--parsable",
                                         "--job-name=gleanmer-sweep",
                                         "--array=0-3%2",
                                         "--output=/o/slurm/%A_%a.log",
                                         "--chdir=/w",
                                         "--partition=arch",
                                         "--time=30",
                                         "--cpus-per-task=2",
                                         "--mem=2G",
                                         "--qos=low",
                                         "--account=x"};
  EXPECT_EQ(a, want);
}

// One array of four tasks; the results and the comparison equal the local backend's.
TEST_F(FakeSlurm, FourPointsAsOneArrayEqualTheLocalBackend) {
  const auto pts = fourPoints();
  std::ostringstream log;
  std::vector<std::string> done;
  const SlurmSweepOutcome o = runSlurmSweep(
      pts, all(4), runner("slurm"), fast(),
      [&](const PointResult& r) { done.push_back(r.point.name); }, log);
  EXPECT_TRUE(o.complete()) << o.incomplete << "\n" << log.str();
  EXPECT_EQ(o.array, "0-3");
  EXPECT_EQ(o.job_id, "100");
  EXPECT_EQ(done.size(), 4u);
  EXPECT_NE(log.str().find("slurm: submitted job 100 (4 tasks, --array=0-3)"), std::string::npos);
  EXPECT_EQ(testing::readText(dir_ / "slurm-state" / "sbatch.calls").find("--wait"),
            std::string::npos);  // polls squeue, never sbatch --wait
  const std::string plan = testing::readText(dir_ / "slurm" / "slurm" / "plan.tsv");
  EXPECT_EQ(std::count(plan.begin(), plan.end(), '\n'), 4);
  EXPECT_NE(plan.find("3\t" + (dir_ / "slurm" / pts[3].name / "point.json").string() + "\t" +
                      (dir_ / "slurm" / pts[3].name).string() + "\n"),
            std::string::npos)
      << plan;
  EXPECT_EQ(testing::readText(dir_ / "slurm" / "slurm" / "job_id"), "100\n");
  for (const PointResult& r : o.results) {
    EXPECT_TRUE(r.ok()) << r.error << r.log_tail;
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_TRUE(r.report);
    EXPECT_EQ(testing::readText(r.dir / "exit_code"), "0\n");
  }
  const auto local = runSweep(pts, runner("local"));
  const auto metrics = selectMetrics({});
  EXPECT_EQ(comparisonMarkdown(compareSweep("t", o.results, 0, metrics)),
            comparisonMarkdown(compareSweep("t", local, 0, metrics)));
  EXPECT_EQ(comparisonJson(compareSweep("t", o.results, 0, metrics)).dump(),
            comparisonJson(compareSweep("t", local, 0, metrics)).dump());
}

// A failed task keeps its own exit code and the last lines of its log; the others are ok.
TEST_F(FakeSlurm, FailedTaskReportsExitCodeAndLogTail) {
  SweepPlan p;
  p.addSetOption("fake.fail=0,1");
  std::ostringstream log;
  const SlurmSweepOutcome o = runSlurmSweep(p.points(), all(2), runner("f"), fast(), {}, log);
  EXPECT_TRUE(o.incomplete.empty()) << o.incomplete;  // every task ended
  EXPECT_FALSE(o.complete());
  EXPECT_EQ(o.to_run, (std::vector<std::size_t>{1}));
  EXPECT_TRUE(o.results[0].ok());
  EXPECT_EQ(o.results[1].exit_code, 3);
  EXPECT_FALSE(o.results[1].not_run);
  EXPECT_NE(o.results[1].error.find("exit code 3"), std::string::npos) << o.results[1].error;
  EXPECT_NE(o.results[1].log_tail.find("fake_runner:"), std::string::npos) << o.results[1].log_tail;
}

// A cancelled task is not run (never failed with a guessed code); the command exits 2 with the
// point listed and the comparison PARTIAL; --resume submits only that point and completes.
TEST_F(FakeSlurm, CancelledTaskIsListedAndResumeRunsOnlyIt) {
  SweepCommandOptions c;
  c.sets = {"accel.cache.size_kb=0,44", "accel.regression.batch=1,16"};
  c.scenario = "room";
  c.runner = kFake + " --scenario {scenario} --out {out}";
  c.out = dir_ / "c";
  c.backend = "slurm";
  c.slurm = fast();
  ::setenv("FAKE_SLURM_CANCEL", "2", 1);
  std::ostringstream out, err;
  EXPECT_EQ(runSweepCommand(c, out, err), kCommandIncomplete) << out.str() << err.str();
  EXPECT_NE(out.str().find("not run: Slurm task 100_2 CANCELLED"), std::string::npos) << out.str();
  EXPECT_NE(err.str().find("sweep: incomplete: 1 of 4 tasks of job 100 ended before their point "
                           "finished (1 CANCELLED)"),
            std::string::npos)
      << err.str();
  EXPECT_NE(err.str().find("\n  2 accel.cache.size_kb-44__accel.regression.batch-1\n"),
            std::string::npos)
      << err.str();
  EXPECT_NE(testing::readText(c.out / "comparison.md").find("(PARTIAL)"), std::string::npos);
  const auto s = testing::readJson(c.out / "sweep.json");
  EXPECT_EQ(s["complete"], false);
  EXPECT_EQ(s["points"][2]["not_run"], true);
  EXPECT_FALSE(std::filesystem::exists(c.out / "accel.cache.size_kb-44__accel.regression.batch-1" /
                                       "exit_code"));

  ::unsetenv("FAKE_SLURM_CANCEL");
  c.resume = true;
  std::ostringstream out2, err2;
  EXPECT_EQ(runSweepCommand(c, out2, err2), kCommandOk) << out2.str() << err2.str();
  EXPECT_NE(out2.str().find("resume: 3 of 4 points complete, 1 to run"), std::string::npos);
  EXPECT_NE(out2.str().find("slurm: submitted job 101 (1 tasks, --array=2)"), std::string::npos)
      << out2.str();
  EXPECT_EQ(testing::readText(c.out / "comparison.md").find("PARTIAL"), std::string::npos);
  EXPECT_EQ(testing::readJson(c.out / "sweep.json")["complete"], true);

  // The same sweep once more with --resume: nothing to submit.
  std::ostringstream out3, err3;
  EXPECT_EQ(runSweepCommand(c, out3, err3), kCommandOk) << err3.str();
  EXPECT_NE(out3.str().find("resume: 4 of 4 points complete, 0 to run"), std::string::npos);
  EXPECT_EQ(out3.str().find("submitted"), std::string::npos) << out3.str();
}

// Slurm keeps no record of an array element scancel'ed while pending: the point is still not
// run, named as gone from the queue.
TEST_F(FakeSlurm, TaskCancelledWhilePendingLeavesNoStateButIsListed) {
  ::setenv("FAKE_SLURM_CANCEL_PENDING", "1", 1);
  std::ostringstream log;
  const SlurmSweepOutcome o = runSlurmSweep(fourPoints(), all(4), runner("p"), fast(), {}, log);
  EXPECT_EQ(o.incomplete,
            "1 of 4 tasks of job 100 ended before their point finished (1 no longer queued)");
  EXPECT_EQ(o.to_run, (std::vector<std::size_t>{1}));
  EXPECT_TRUE(o.results[1].not_run);
  EXPECT_NE(o.results[1].error.find("Slurm task 100_1 is no longer in the queue"),
            std::string::npos)
      << o.results[1].error;
  EXPECT_TRUE(o.results[3].ok());
}

// squeue failing for lost_after_seconds = the cluster is gone: incomplete, every point to run.
TEST_F(FakeSlurm, LostControllerEndsWithThePointsStillToRun) {
  ::setenv("FAKE_SLURM_HOLD", "1", 1);
  ::setenv("FAKE_SQUEUE_DOWN", "1", 1);
  SlurmOptions s = fast();
  s.lost_after_seconds = 0.3;
  std::ostringstream log;
  const SlurmSweepOutcome o = runSlurmSweep(fourPoints(), all(4), runner("l"), s, {}, log);
  EXPECT_NE(o.incomplete.find("lost contact with the Slurm controller"), std::string::npos)
      << o.incomplete;
  EXPECT_NE(o.incomplete.find("Unable to contact slurm controller"), std::string::npos);
  EXPECT_EQ(o.to_run, all(4));
  for (const PointResult& r : o.results)
    EXPECT_TRUE(r.not_run);
}

// The wait timeout scancels the job and lists every point still to run.
TEST_F(FakeSlurm, WaitTimeoutCancelsTheJob) {
  ::setenv("FAKE_SLURM_HOLD", "1", 1);
  SlurmOptions s = fast();
  s.timeout_seconds = 0.3;
  std::ostringstream log;
  const SlurmSweepOutcome o = runSlurmSweep(fourPoints(), all(4), runner("t"), s, {}, log);
  EXPECT_NE(o.incomplete.find("gave up waiting after 0 s (--wait-timeout); cancelled job 100"),
            std::string::npos)
      << o.incomplete;
  EXPECT_EQ(testing::readText(dir_ / "slurm-state" / "scancel.calls"), "100\n");
  EXPECT_EQ(o.to_run, all(4));
}

// A refused submission is an error with sbatch's message; a job of an earlier submission that is
// still queued blocks a new one (their tasks would share folders).
TEST_F(FakeSlurm, RefusedOrOverlappingSubmissionIsAnError) {
  ::setenv("FAKE_SBATCH_REFUSE", "More processors requested than permitted", 1);
  std::ostringstream log;
  try {
    runSlurmSweep(fourPoints(), all(4), runner("r"), fast(), {}, log);
    ADD_FAILURE() << "no SweepError";
  } catch (const SweepError& e) {
    EXPECT_NE(std::string(e.what()).find("More processors requested than permitted"),
              std::string::npos)
        << e.what();
  }
  ::unsetenv("FAKE_SBATCH_REFUSE");
  ::setenv("FAKE_SLURM_HOLD", "1", 1);
  SlurmOptions s = fast();
  s.timeout_seconds = 0.2;
  // A held job: the wait times out and scancels it; then one of its tasks is queued again.
  const auto first = runSlurmSweep(fourPoints(), all(4), runner("o"), s, {}, log);
  ASSERT_FALSE(first.job_id.empty());
  testing::writeText(dir_ / "slurm-state" / first.job_id / "0", "PENDING\n");
  try {
    runSlurmSweep(fourPoints(), all(4), runner("o"), s, {}, log);
    ADD_FAILURE() << "no SweepError";
  } catch (const SweepError& e) {
    EXPECT_NE(std::string(e.what()).find("is still queued or running"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gleanmer::power
