// `tubeswarm sweep --executor slurm` on a real single-node Slurm cluster (Debian's slurm-wlm and munge),
// which CTest starts before these tests and stops after them (tools/slurm_cluster.sh, tests/CMakeLists.txt).
// If the daemons could not start, these tests do not run and CTest fails with the daemons' logs.
#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <sys/stat.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "sweep_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;
using test::read_file;
using test::run_tubeswarm;

class Slurm : public ::testing::Test {
 protected:
  void SetUp() override {
    ::setenv("SLURM_CONF", TUBESWARM_SLURM_CONF, 0);  // the test cluster's, unless another is named
    const auto r = test::run_shell("sinfo -h -o %T 2>&1");
    ASSERT_EQ(r.status, 0) << "the test cluster (" << std::getenv("SLURM_CONF") << ") does not answer: " << r.output
                           << "; ctest starts it (slurm_cluster_start)";
  }
};

std::string sweep(const fs::path& spec, const fs::path& out, const std::string& extra = "") {
  return "sweep '" + spec.string() + "' --out '" + out.string() + "' " + extra;
}

// The Slurm job id of a sweep's submission N, as sbatch gave it (DIR/slurm/submission-N.job).
std::string job_of(const fs::path& out, int n) {
  const std::string text = read_file(out / ("slurm/submission-" + std::to_string(n) + ".job"));
  return text.substr(0, text.find('\n'));
}

// Each task's state as squeue tells it, by task number (none for a job Slurm has forgotten).
std::map<std::string, std::string> task_states(const std::string& job) {
  std::map<std::string, std::string> states;
  std::istringstream in(test::run_shell("squeue -h -r -j " + job + " --states=all -o '%K %T' 2>/dev/null").output);
  for (std::string task, state; in >> task >> state;) states[task] = state;
  return states;
}

// Whether every task of `job` squeue still lists has ended: the cluster no longer runs any of it.
bool job_gone(const std::string& job) {
  for (const auto& [task, state] : task_states(job))
    if (state != "COMPLETED" && state != "CANCELLED" && state != "FAILED") return false;
  return true;
}

// An squeue first on the PATH of the command the test starts, that fails as one does while the controller
// restarts, printing `error`; the PATH=... entry that puts it first.
std::string path_with_failing_squeue(const fs::path& dir, const std::string& error) {
  fs::create_directories(dir / "bin");
  test::write_file(dir / "bin/squeue", "#!/bin/sh\necho '" + error + "' >&2\nexit 1\n");
  fs::permissions(dir / "bin/squeue", fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
  return "PATH=" + (dir / "bin").string() + ":" + std::getenv("PATH");
}

// A spec of two points x `repetitions` runs of about a second each (the paper's 30 s at dt = 2 ms).
std::string slow_spec(const fs::path& dir, int repetitions) {
  return test::write_file(dir / "slow.yaml", "scene: " + test::source_path("scenes/paper_narrow.yaml") +
                                                 "\nset: {simulation.dt: 0.002}\ngrid: {controller.k4: [0, 4]}\nrepetitions: " +
                                                 std::to_string(repetitions) + "\n");
}

// The runs sweep.json counts done.
size_t runs_done(const fs::path& out) {
  const nlohmann::json m = nlohmann::json::parse(read_file(out / "sweep.json"));
  size_t done = 0;
  for (const auto& run : m["runs"]) done += run["status"] == "done";
  return done;
}

// runs.csv's cell for run `id` in column `name` ("" if there is none).
std::string runs_cell(const fs::path& out, const std::string& id, const std::string& name) {
  const auto rows = test::csv_rows(read_file(out / "runs.csv"));
  if (rows.empty()) return "";
  const auto column = std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin();
  for (const auto& row : rows)
    if (row[0] == id && static_cast<size_t>(column) < row.size()) return row[static_cast<size_t>(column)];
  return "";
}

// The submission scripts a sweep wrote: one per sbatch.
size_t submissions(const fs::path& out) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(out / "slurm"))
    n += e.path().filename().string().rfind("submission-", 0) == 0 && e.path().extension() == ".sbatch";
  return n;
}

TEST_F(Slurm, ASweepThroughSlurmGivesTheLocalExecutorsTables) {
  const auto dir = test::temp_dir("slurm_same");
  const std::string spec = test::small_spec(dir);
  const auto slurm = run_tubeswarm(sweep(spec, dir / "slurm", "--executor slurm --runs-per-task 4"));
  ASSERT_EQ(slurm.status, 0) << slurm.output;
  EXPECT_NE(slurm.output.find("runs in 3 array tasks"), std::string::npos) << slurm.output;
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "local", "-q")).status, 0);
  EXPECT_EQ(test::runs_without_wall_times(dir / "slurm"), test::runs_without_wall_times(dir / "local"));
  EXPECT_EQ(read_file(dir / "slurm/points.csv"), read_file(dir / "local/points.csv"));
  EXPECT_TRUE(fs::exists(dir / "slurm/slurm/submission-0.sbatch"));
  // Each task ran its four runs in one worker process: each run folder's marker keeps its writer's pid.
  std::set<std::string> writers;
  for (const auto& e : fs::directory_iterator(dir / "slurm/runs")) writers.insert(read_file(e.path() / ".tubeswarm"));
  EXPECT_EQ(writers.size(), 3u);
  fs::remove_all(dir);
}

TEST_F(Slurm, ATaskKilledWithScancelIsReportedAndAResumedSweepCompletesIt) {
  const auto dir = test::temp_dir("slurm_cancel");
  const std::string slow = slow_spec(dir, 6);  // 12 runs of about a second, six to a task
  const fs::path out = dir / "out";
  const pid_t pid = test::spawn_tubeswarm({"sweep", slow, "--out", out.string(), "--executor", "slurm", "--runs-per-task", "6"},
                                          {"", (dir / "log.txt").string(), {}});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  ASSERT_TRUE(test::await([&] { return fs::exists(out / "status/p000-r00.json"); }, "task 0's first run ending", 120, pid));
  ASSERT_TRUE(test::await([&] { return fs::exists(out / "slurm/submission-0.job"); }, "the job id written", 30, pid));
  const nlohmann::json sub = nlohmann::json::parse(read_file(out / "slurm/submission-0.json"));
  ASSERT_EQ(sub["tasks"].size(), 2u);
  const std::string last = sub["tasks"][0].back()["id"];
  const std::string job = job_of(out, 0);
  // Task 0 is running (squeue) and has runs left (its last has no status): five runs of a second each,
  // against the milliseconds to scancel.
  ASSERT_EQ(task_states(job)["0"], "RUNNING");
  ASSERT_FALSE(fs::exists(out / ("status/" + last + ".json")));
  ASSERT_EQ(test::run_shell("scancel " + job + "_0").status, 0);
  EXPECT_EQ(test::wait_exit(pid, 120), 1) << read_file(dir / "log.txt");
  EXPECT_EQ(task_states(job)["0"], "CANCELLED");
  const size_t done = runs_done(out);
  EXPECT_GE(done, 1u);
  EXPECT_LT(done, 12u);
  // The run the cancelled task did not reach: failed, with the task's state.
  EXPECT_EQ(runs_cell(out, last, "status"), "failed") << read_file(out / "runs.csv");
  EXPECT_NE(runs_cell(out, last, "error").find("ended (CANCELLED)"), std::string::npos) << read_file(out / "runs.csv");
  const auto again = run_tubeswarm(sweep(slow, out, "--executor slurm --runs-per-task 6"));
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("12 of 12 runs done"), std::string::npos) << again.output;
  fs::remove_all(dir);
}

// An array task runs its runs in a worker process; a worker that dies in a run (kill -9, as a crash would
// end it) fails that run alone, and the task runs the rest in another worker and ends.
TEST_F(Slurm, ARunWhoseWorkerDiesInATaskFailsAloneAndTheTaskRunsTheRest) {
  const auto dir = test::temp_dir("slurm_worker_dies");
  const std::string slow = slow_spec(dir, 3);  // 6 runs of about a second, all in one task
  const fs::path out = dir / "out";
  const pid_t pid = test::spawn_tubeswarm({"sweep", slow, "--out", out.string(), "--executor", "slurm", "--runs-per-task", "6"},
                                          {"", (dir / "log.txt").string(), {}});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  // Killed inside its second run: once that run's folder is claimed (between two runs the worker has begun
  // none, and a death there fails no run, as it should).
  const fs::path marker = out / "runs/p000-r01/.tubeswarm";
  ASSERT_TRUE(test::await([&] { return fs::exists(marker) && !read_file(marker).empty(); }, "the task's second run begun", 120, pid));
  ASSERT_TRUE(fs::exists(out / "status/p000-r00.json"));
  const pid_t worker = static_cast<pid_t>(std::stol(read_file(marker)));
  ASSERT_EQ(::kill(worker, SIGKILL), 0);
  EXPECT_EQ(test::wait_exit(pid, 120), 1) << read_file(dir / "log.txt");
  EXPECT_EQ(runs_done(out), 5u) << read_file(out / "runs.csv");
  EXPECT_EQ(runs_cell(out, "p000-r00", "status"), "done");
  EXPECT_EQ(runs_cell(out, "p000-r01", "status"), "failed") << read_file(out / "runs.csv");
  EXPECT_EQ(runs_cell(out, "p000-r01", "exit"), "137");
  fs::remove_all(dir);
}

// A task whose workers end badly after their runs finished (exit status 3 at the process's very end: the test
// plugin's mode 5, as a crash at exit would) says so in its output and ends FAILED; the sweep names the task
// and its output, keeps the runs, and exits 1.
TEST_F(Slurm, ATaskWhoseWorkerFailsAfterItsRunsEndsFailedAndTheSweepSaysSo) {
  const auto dir = test::temp_dir("slurm_worker_exit");
  const std::string spec = test::write_file(dir / "spec.yaml", "scene: " + test::source_path("scenes/paper_narrow.yaml") +
                                            "\nset: {simulation.duration: 0.2, controller.type: plugin, controller.plugin: " +
                                            TEST_PLUGIN_hostile + ", controller.params: {mode: 5}}\n"
                                            "grid: {controller.k2: [1, 2]}\n");
  const fs::path out = dir / "out";
  const auto r = run_tubeswarm(sweep(spec, out, "--executor slurm --runs-per-task 2"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("2 of 2 runs done"), std::string::npos) << r.output;
  const std::string job = job_of(out, 0);
  const std::string task_out = (out / ("slurm/task-" + job + "_0.out")).string();
  EXPECT_NE(r.output.find("array task " + job + "_0 ended FAILED after its runs had finished; " + task_out + " says why"),
            std::string::npos) << r.output;
  EXPECT_NE(read_file(task_out).find("tubeswarm sweep-task: a sweep worker ended (exit status 3) after its runs"),
            std::string::npos) << read_file(task_out);
  fs::remove_all(dir);
}

// kill -9 of a sweep leaves its Slurm job running; the resume cancels it and waits for it to leave before
// submitting, so that no run runs twice at once (it once resubmitted two runs the old job still ran).
// The first call's job is held (begin=now+600) so that it is certainly still on the cluster when the sweep is
// killed and when the resume starts: no race with the job's own end. The resume's scancel acts 3 s after it
// returns (a scancel first on its PATH that answers at once and cancels in the background, noting the time
// just before): the resume must wait for the old job to leave before it submits, so its submission is
// written after that time.
TEST_F(Slurm, AResumeAfterKillNineCancelsTheJobLeftAndWaitsForItToLeaveBeforeSubmitting) {
  const auto dir = test::temp_dir("slurm_kill9");
  const std::string spec = test::write_file(dir / "spec.yaml", "scene: " + test::source_path("scenes/paper_narrow.yaml") +
                                            "\nset: {simulation.duration: 1}\ngrid: {controller.k4: [0, 4]}\nrepetitions: 3\n");
  const pid_t pid = test::spawn_tubeswarm({"sweep", spec, "--out", (dir / "out").string(), "--executor", "slurm",
                                           "--runs-per-task", "6", "--slurm-opt", "begin=now+600"});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  const auto job_of = [&](const char* file) {
    const std::string text = read_file(dir / "out/slurm" / file);
    return text.substr(0, text.find('\n'));
  };
  ASSERT_TRUE(test::await([&] { return fs::exists(dir / "out/slurm/submission-0.job"); }, "the first submission", 60, pid));
  const std::string old_job = job_of("submission-0.job");
  ASSERT_TRUE(test::await([&] { return test::run_shell("squeue -h -j " + old_job + " -o %T 2>&1").output.find("PENDING") == 0; },
                          "squeue showing job " + old_job + " PENDING", 60, pid));
  ::kill(pid, SIGKILL);
  EXPECT_EQ(test::wait_exit(pid, 10), 128 + SIGKILL);
  fs::create_directories(dir / "bin");
  const std::string real_scancel = test::run_shell("command -v scancel").output;
  test::write_file(dir / "bin/scancel", "#!/bin/sh\n( sleep 3; date +%s.%N > '" + (dir / "cancelled_at").string() + "'; " +
                                            real_scancel.substr(0, real_scancel.find('\n')) + " \"$@\" ) >/dev/null 2>&1 &\n");
  fs::permissions(dir / "bin/scancel", fs::perms::owner_all);
  const auto again = test::run_tubeswarm_args(
      {"sweep", spec, "--out", (dir / "out").string(), "--executor", "slurm", "--runs-per-task", "6"},
      {"", (dir / "again.txt").string(), {"PATH=" + (dir / "bin").string() + ":" + std::getenv("PATH")}});
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("cancelling Slurm job " + old_job + ", left running by an earlier call"), std::string::npos)
      << again.output;
  // Submitted after the old job's cancel was asked for and had acted: the wait happened.
  const double asked = std::stod(read_file(dir / "cancelled_at"));
  struct stat written {};
  ASSERT_EQ(::stat((dir / "out/slurm/submission-1.job").c_str(), &written), 0);
  const double submitted = static_cast<double>(written.st_mtim.tv_sec) + 1e-9 * static_cast<double>(written.st_mtim.tv_nsec);
  EXPECT_GT(submitted, asked) << "the new job was submitted before the old one's cancel acted";
  EXPECT_NE(again.output.find("6 of 6 runs done"), std::string::npos) << again.output;
  // The old job was cancelled before it ran anything, and the runs are the new job's.
  const auto state = test::run_shell("squeue -h -j " + old_job + " --states=all -o %T 2>&1");
  EXPECT_TRUE(state.output.empty() || state.output.find("CANCELLED") == 0) << state.output;
  ASSERT_TRUE(fs::exists(dir / "out/slurm/submission-1.job"));
  EXPECT_NE(job_of("submission-1.job"), old_job);
  fs::remove_all(dir);
}

TEST_F(Slurm, AFolderWithSpacesAndQuotesAndAnOptionWithSpacesGoThroughTheRealSbatch) {
  // What broke sbatch when the folder and the options were lines of the script: now arguments of sbatch.
  const auto dir = test::temp_dir("slurm_hostile");
  const std::string spec = test::small_spec(dir);
  const fs::path out = dir / "a folder with 'quotes' and spaces";
  const auto r = run_tubeswarm("sweep '" + spec + "' --out \"" + out.string() +
                               "\" --executor slurm --runs-per-task 12 --slurm-opt 'comment=x --array=0-9 --output=/tmp/x'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("runs in 1 array tasks"), std::string::npos) << r.output;  // not 10: nothing smuggled
  EXPECT_TRUE(fs::exists(out / "points.csv"));
  EXPECT_FALSE(fs::exists("/tmp/x"));
  // The submission records sbatch's command line, the option whole among its arguments.
  const auto submission = nlohmann::json::parse(read_file(out / "slurm/submission-0.json"));
  const auto args = submission.at("sbatch").get<std::vector<std::string>>();
  EXPECT_NE(std::find(args.begin(), args.end(), "--comment=x --array=0-9 --output=/tmp/x"), args.end());
  fs::remove_all(dir);
}

// YAML's single-quoted form of `s` (' doubled): the spec holds the hostile text as it is.
std::string yaml_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// Text a shell would run: a command substitution, backticks, a second command, quotes, spaces and %.
std::string hostile(const std::string& tag) {
  return "it's \"" + tag + "\" $(touch pwned_" + tag + "_1) `touch pwned_" + tag + "_2`; touch pwned_" + tag + "_3 %s %j";
}

TEST_F(Slurm, HostileScenePathsSpecValuesAndFolderReachTheRunsLiterallyAndRunNothing) {
  const auto dir = test::temp_dir("slurm_injection");
  const fs::path scene_dir = dir / hostile("scene");
  fs::create_directories(scene_dir);
  const fs::path scene = scene_dir / "paper.yaml";
  fs::copy_file(test::source_path("scenes/paper_narrow.yaml"), scene);
  const std::string spec = test::write_file(
      dir / "spec.yaml", "scene: " + yaml_quoted(scene.string()) + "\nset: {simulation.duration: 0.5, description: " +
                             yaml_quoted(hostile("set")) + "}\ngrid: {name: [" + yaml_quoted(hostile("grid0")) + ", " +
                             yaml_quoted(hostile("grid1")) + "]}\n");
  // The folder, but for % (a pattern of sbatch's --output, refused below).
  const fs::path out = dir / ("out it's \"q\" $(touch pwned_out_1) `touch pwned_out_2`; touch pwned_out_3 & x");
  const test::Spawned here{dir.string(), (dir / "log.txt").string(), {}};
  const auto r = test::run_tubeswarm_args({"sweep", spec, "--out", out.string(), "--executor", "slurm", "--runs-per-task", "2"}, here);
  // Nothing the text held ran: no file of its commands anywhere the sweep, its tasks or its runs worked.
  const auto nothing_ran = [&] {
    for (const auto& e : fs::recursive_directory_iterator(dir))
      EXPECT_EQ(e.path().filename().string().rfind("pwned_", 0), std::string::npos) << e.path();
  };
  nothing_ran();
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 of 2 runs done"), std::string::npos) << r.output;

  // The script's command as bash itself splits it: the folder one word, whole.
  std::string script = read_file(out / "slurm/submission-0.sbatch");
  const size_t exec = script.find("\nexec ");
  ASSERT_NE(exec, std::string::npos) << script;
  script.replace(exec + 1, 4, "printf '%s\\n'");
  test::write_file(dir / "words.sh", script);
  const auto words = test::run_shell("cd '" + dir.string() + "' && SLURM_ARRAY_TASK_ID=7 bash words.sh");
  EXPECT_EQ(words.output, std::string(TUBESWARM_EXE) + "\nsweep-task\n" + out.string() + "\n0\n7\n");

  // The runs got the text as written: the grid's name and the scene's path in summary.json, set's value on
  // each run's command line (the YAML it is, read back).
  for (int k = 0; k < 2; ++k) {
    const auto summary = nlohmann::json::parse(read_file(out / ("runs/p00" + std::to_string(k) + "-r00/summary.json")));
    EXPECT_EQ(summary["scene"], hostile("grid" + std::to_string(k)));
    EXPECT_EQ(summary["source"], scene.string());
  }
  const auto submission = nlohmann::json::parse(read_file(out / "slurm/submission-0.json"));
  size_t descriptions = 0;
  for (const auto& job : submission["tasks"][0])
    for (const auto& arg : job["args"])
      if (arg.get<std::string>().rfind("description=", 0) == 0) {
        ++descriptions;
        EXPECT_EQ(YAML::Load(arg.get<std::string>().substr(12)).as<std::string>(), hostile("set"));
      }
  EXPECT_EQ(descriptions, 2u);

  // % in the folder: refused before anything is written or submitted.
  const auto percent = test::run_tubeswarm_args({"sweep", spec, "--out", (dir / "o%j it's").string(), "--executor", "slurm"},
                                                {dir.string(), (dir / "percent.txt").string(), {}});
  EXPECT_EQ(percent.status, 2) << percent.output;
  EXPECT_NE(percent.output.find("command line (--out "), std::string::npos) << percent.output;
  EXPECT_FALSE(fs::exists(dir / "o%j it's"));

  nothing_ran();
  fs::remove_all(dir);
}

TEST_F(Slurm, AFailingCombinationIsResubmittedRetryTimesThenFailedAndTheOthersAreKept) {
  const auto dir = test::temp_dir("slurm_retry");
  // As SweepCommand.AFailedRunIsShownRetriedAndLosesNoOther: p003 (r_a below r_s) fails, both repetitions.
  const std::string spec = test::write_file(dir / "spec.yaml",
      "scene: " + test::source_path("scenes/paper_narrow.yaml") + "\nset: {simulation.duration: 1}\n"
      "grid:\n  robots.safety_radius: [0.5, 0.6]\n  robots.avoidance_radius: [0.7, 0.55]\nrepetitions: 2\n");
  const fs::path out = dir / "out";
  const auto r = run_tubeswarm(sweep(spec, out, "--executor slurm --retry 2 --runs-per-task 4"));
  EXPECT_EQ(r.status, 1) << r.output;
  // Two retries, then failed: RETRY, RETRY, FAILED in that order.
  const std::string retry = "RETRY  p003-r00 (exit 2)", failed = "FAILED p003-r00 (exit 2)";
  const size_t first = r.output.find(retry), second = r.output.find(retry, first + 1);
  ASSERT_NE(second, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(retry, second + 1), std::string::npos) << r.output;
  EXPECT_GT(r.output.find(failed), second) << r.output;
  EXPECT_NE(r.output.find(failed), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("6 of 8 runs done"), std::string::npos) << r.output;
  // The first submission and one a retry (N = 2), each retry with the two failing runs only.
  EXPECT_EQ(submissions(out), 3u);
  for (int n = 1; n <= 2; ++n) {
    const auto sub = nlohmann::json::parse(read_file(out / ("slurm/submission-" + std::to_string(n) + ".json")));
    std::set<std::string> ids;
    for (const auto& task : sub["tasks"])
      for (const auto& job : task) ids.insert(job["id"].get<std::string>());
    EXPECT_EQ(ids, (std::set<std::string>{"p003-r00", "p003-r01"})) << n;
  }
  for (const std::string id : {"p000-r00", "p000-r01", "p001-r00", "p001-r01", "p002-r00", "p002-r01"}) {
    EXPECT_EQ(runs_cell(out, id, "status"), "done") << id;
    EXPECT_EQ(nlohmann::json::parse(read_file(out / ("status/" + id + ".json")))["exit"], 0) << id;
  }
  EXPECT_EQ(runs_cell(out, "p003-r01", "status"), "failed");
  EXPECT_EQ(runs_cell(out, "p003-r01", "exit"), "2");
  fs::remove_all(dir);
}

TEST_F(Slurm, CtrlCCancelsTheSweepsJobOnTheClusterAndTheSameCommandFinishesIt) {
  const auto dir = test::temp_dir("slurm_sigint");
  const std::string slow = slow_spec(dir, 6);
  const fs::path out = dir / "out";
  const pid_t pid = test::spawn_tubeswarm({"sweep", slow, "--out", out.string(), "--executor", "slurm", "--runs-per-task", "6"},
                                          {"", (dir / "log.txt").string(), {}});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  ASSERT_TRUE(test::await([&] { return fs::exists(out / "status/p000-r00.json"); }, "the first run ending", 120, pid));
  ASSERT_TRUE(test::await([&] { return fs::exists(out / "slurm/submission-0.job"); }, "the job id written", 30, pid));
  const std::string job = job_of(out, 0);
  ASSERT_EQ(task_states(job)["0"], "RUNNING");  // with five runs of a second left
  ::kill(pid, SIGINT);
  EXPECT_EQ(test::wait_exit(pid, 120), 128 + SIGINT) << read_file(dir / "log.txt");
  EXPECT_NE(read_file(dir / "log.txt").find("sweep stopped by SIGINT"), std::string::npos) << read_file(dir / "log.txt");
  // The sweep ended after its job: nothing of it runs on, and the task that ran was cancelled, not finished.
  EXPECT_TRUE(job_gone(job)) << test::run_shell("squeue -r -j " + job + " --states=all").output;
  EXPECT_EQ(task_states(job)["0"], "CANCELLED");
  const size_t done = runs_done(out);
  EXPECT_GE(done, 1u);
  EXPECT_LT(done, 12u);
  EXPECT_EQ(submissions(out), 1u);
  const auto again = run_tubeswarm(sweep(slow, out, "--executor slurm --runs-per-task 6"));
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("12 of 12 runs done (" + std::to_string(12 - done) + " this time"), std::string::npos)
      << again.output;
  fs::remove_all(dir);
}

TEST_F(Slurm, ASweepWhoseSqueueKeepsFailingStopsAfterItsPatienceAndSaysTheJobMayStillRun) {
  const auto dir = test::temp_dir("slurm_silent");
  const std::string path = path_with_failing_squeue(
      dir, "squeue: error: slurm_load_jobs error: Unable to contact slurm controller (connect failure)");
  const std::string spec = test::small_spec(dir, 0.5);
  const fs::path out = dir / "out";
  // The job may not start for ten minutes (sbatch --begin): no run can end before the sweep gives up.
  const pid_t pid = test::spawn_tubeswarm({"sweep", spec, "--out", out.string(), "--executor", "slurm", "--runs-per-task",
                                           "12", "--slurm-opt", "begin=now+600", "--slurm-patience", "1"},
                                          {"", (dir / "log.txt").string(), {path}});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  // Bounded: the patience and one poll of squeue (2 s), far inside the minute.
  EXPECT_EQ(test::wait_exit(pid, 60), 1) << read_file(dir / "log.txt");
  const std::string log = read_file(dir / "log.txt");
  const std::string job = job_of(out, 0);
  EXPECT_NE(log.find("tubeswarm: squeue has failed for more than 1 s (squeue: error: slurm_load_jobs error: Unable to contact "
                     "slurm controller (connect failure)); Slurm job " + job + " may still be running: run the same "
                     "command again later to collect and resume it"), std::string::npos) << log;
  EXPECT_NE(log.find("0 of 12 runs done"), std::string::npos) << log;
  EXPECT_EQ(runs_done(out), 0u);
  // The message is true: the cluster still holds the job, waiting to start; the test removes it.
  EXPECT_EQ(task_states(job)["0"], "PENDING");
  ASSERT_EQ(test::run_shell("scancel " + job).status, 0);
  ASSERT_TRUE(test::await([&] { return job_gone(job); }, "the job leaving after scancel", 60));
  fs::remove_all(dir);
}

// Ctrl-C while squeue fails: the sweep cancels its job and ends at once, saying the end is not confirmed,
// however long its patience (it once polled on for the whole patience).
// batch follows its renders' job as a sweep does: its own --slurm-patience, not the default 300 s.
TEST_F(Slurm, ABatchWhoseSqueueKeepsFailingStopsAfterItsPatience) {
  const auto dir = test::temp_dir("slurm_batch_silent");
  const std::string path = path_with_failing_squeue(dir, "squeue: error: Unable to contact slurm controller");
  const fs::path out = dir / "out";
  const auto r = test::run_tubeswarm_args(
      {"batch", test::source_path("scenes/paper_narrow.yaml"), "--out", out.string(), "--executor", "slurm",
       "--slurm-opt", "begin=now+600", "--slurm-patience", "1"},
      {"", (dir / "log.txt").string(), {path}}, 60);
  EXPECT_EQ(r.status, 1) << r.output;
  const std::string job = job_of(out, 0);
  EXPECT_NE(r.output.find("squeue has failed for more than 1 s (squeue: error: Unable to contact slurm controller); "
                          "Slurm job " + job + " may still be running"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0 of 1 scenes rendered, 1 not finished (see above)"), std::string::npos) << r.output;
  ASSERT_EQ(test::run_shell("scancel " + job).status, 0);
  ASSERT_TRUE(test::await([&] { return job_gone(job); }, "the job leaving after scancel", 60));
  fs::remove_all(dir);
}

TEST_F(Slurm, CtrlCWhileSqueueFailsCancelsTheJobAndEndsAtOnce) {
  const auto dir = test::temp_dir("slurm_silent_stop");
  const std::string path = path_with_failing_squeue(dir, "squeue: error: Unable to contact slurm controller");
  const fs::path out = dir / "out";
  const pid_t pid = test::spawn_tubeswarm({"sweep", test::small_spec(dir, 0.5), "--out", out.string(), "--executor", "slurm",
                                           "--runs-per-task", "12", "--slurm-opt", "begin=now+600", "--slurm-patience", "3600"},
                                          {"", (dir / "log.txt").string(), {path}});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  ASSERT_TRUE(test::await([&] { return fs::exists(out / "slurm/submission-0.job"); }, "the submission", 60, pid));
  const std::string job = job_of(out, 0);
  ::kill(pid, SIGINT);
  EXPECT_EQ(test::wait_exit(pid, 20), 130) << read_file(dir / "log.txt");
  const std::string log = read_file(dir / "log.txt");
  EXPECT_NE(log.find("Slurm job " + job + " was cancelled, but squeue fails (squeue: error: Unable to contact slurm "
                     "controller), so its end is not confirmed"), std::string::npos) << log;
  // The real squeue: the job is gone from the cluster.
  EXPECT_TRUE(test::await([&] { return job_gone(job); }, "job " + job + " leaving the cluster", 60));
  fs::remove_all(dir);
}

// MaxArraySize 5 allows tasks 0..4, exactly: 10 runs are 5 tasks of 2 (a limit of 4 would make 4 tasks of 3).
TEST_F(Slurm, TheArrayTakesAllOfMaxArraySizeAndNoMore) {
  const auto dir = test::temp_dir("slurm_limit");
  const std::string spec = test::write_file(dir / "spec.yaml", "scene: " + test::source_path("scenes/paper_narrow.yaml") +
                                            "\ngrid: {controller.k4: [0, 4]}\nrepetitions: 5\n");
  const auto r = run_tubeswarm(sweep(spec, dir / "out", "--executor slurm --runs-per-task 1 --dry-run"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("# 10 runs in 5 array tasks of at most 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" '--array=0-4' "), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST_F(Slurm, ASweepOfMoreTasksThanMaxArraySizeGoesInOneArrayOfLargerTasksEachRunOnce) {
  const auto dir = test::temp_dir("slurm_chunks");
  // 12 runs a task each would need tasks 0..11; the test cluster's MaxArraySize = 5 allows 0..4, so each
  // task takes ceil(12 / 5) = 3 runs: 4 tasks, in one submission.
  const std::string spec = test::small_spec(dir, 0.5);
  const fs::path out = dir / "out";
  const auto r = run_tubeswarm(sweep(spec, out, "--executor slurm --runs-per-task 1"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("12 runs in 4 array tasks"), std::string::npos) << r.output;
  EXPECT_EQ(submissions(out), 1u);
  const auto sub = nlohmann::json::parse(read_file(out / "slurm/submission-0.json"));
  const auto args = sub["sbatch"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(args.begin(), args.end(), "--array=0-3"), args.end());
  ASSERT_EQ(sub["tasks"].size(), 4u);
  std::multiset<std::string> planned;
  for (const auto& task : sub["tasks"]) {
    EXPECT_EQ(task.size(), 3u);
    for (const auto& job : task) planned.insert(job["id"].get<std::string>());
  }
  // Each run ran once: one line in the task logs, its status exit 0, done in runs.csv.
  std::multiset<std::string> ran;
  const std::string job = job_of(out, 0);
  for (int t = 0; t < 4; ++t) {
    std::istringstream log(read_file(out / ("slurm/task-" + job + "_" + std::to_string(t) + ".out")));
    for (std::string line; std::getline(log, line);)
      if (line.find(": exit 0 in ") != std::string::npos) ran.insert(line.substr(0, line.find(':')));
  }
  EXPECT_EQ(ran, planned);
  EXPECT_EQ(planned.size(), 12u);
  for (const std::string& id : std::set<std::string>(planned.begin(), planned.end())) {
    EXPECT_EQ(planned.count(id), 1u) << id;
    EXPECT_EQ(nlohmann::json::parse(read_file(out / ("status/" + id + ".json")))["exit"], 0) << id;
    EXPECT_EQ(runs_cell(out, id, "status"), "done") << id;
  }
  fs::remove_all(dir);
}

TEST_F(Slurm, BatchRendersEachSceneInAnArrayTaskOfItsOwn) {
  const auto dir = test::temp_dir("slurm_batch");
  const auto r = run_tubeswarm("batch " + test::source_path("scenes/paper_narrow.yaml") + " " +
                               test::source_path("scenes/cosine_neck.yaml") + " --out '" + (dir / "out").string() +
                               "' --executor slurm --duration 1 --width 160 --height 96 --fps 5 --samples 1 --no-plots");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 runs in 2 array tasks"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out/paper_narrow/video.mp4"));
  EXPECT_TRUE(fs::exists(dir / "out/cosine_neck/summary.json"));
  EXPECT_NE(read_file(dir / "out/batch.csv").find("scenes/cosine_neck.yaml,25,"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
