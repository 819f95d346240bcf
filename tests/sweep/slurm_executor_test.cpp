// `tubeswarm sweep --executor slurm` on a real single-node Slurm cluster (Debian's slurm-wlm and munge),
// which CTest starts before these tests and stops after them (tools/slurm_cluster.sh, tests/CMakeLists.txt).
// If the daemons could not start, these tests do not run and CTest fails with the daemons' logs.
#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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
  fs::remove_all(dir);
}

TEST_F(Slurm, ATaskKilledWithScancelIsReportedAndAResumedSweepCompletesIt) {
  const auto dir = test::temp_dir("slurm_cancel");
  // Runs of about a second (the paper's 30 s at dt = 2 ms), six to a task: task 0 is still running when cancelled.
  const std::string slow = test::write_file(dir / "slow.yaml", "scene: " + test::source_path("scenes/paper_narrow.yaml") +
                                          "\nset: {simulation.dt: 0.002}\ngrid: {controller.k4: [0, 4]}\nrepetitions: 6\n");
  const pid_t pid = test::spawn_tubeswarm({"sweep", slow, "--out", (dir / "out").string(), "--executor", "slurm",
                                           "--runs-per-task", "6"});
  ASSERT_GT(pid, 0);
  // Wait for task 0's first run to end, then cancel that task.
  for (int k = 0; k < 6000 && !fs::exists(dir / "out/status/p000-r00.json"); ++k) ::usleep(10'000);
  ASSERT_TRUE(fs::exists(dir / "out/status/p000-r00.json"));
  const nlohmann::json sub = nlohmann::json::parse(read_file(dir / "out/slurm/submission-0.json"));
  ASSERT_EQ(sub["tasks"].size(), 2u);
  // Task 0 of this sweep's own job (the other tests' jobs share the cluster): its script is in DIR/out/slurm.
  const auto q = test::run_shell("squeue -h -r -o '%i %K %o' | awk -v d='" + (dir / "out/slurm/").string() +
                                 "' '$2 == 0 && index($3, d) == 1 {print $1}'");
  ASSERT_FALSE(q.output.empty()) << q.output;
  const std::string task = q.output.substr(0, q.output.find('\n'));
  ASSERT_EQ(test::run_shell("scancel " + task).status, 0);
  EXPECT_EQ(test::wait_exit(pid, 120), 1);
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out/sweep.json"));
  size_t done = 0;
  for (const auto& run : m["runs"]) done += run["status"] == "done";
  EXPECT_GE(done, 1u);
  EXPECT_LT(done, 12u);
  const std::string runs = read_file(dir / "out/runs.csv");
  EXPECT_NE(runs.find("CANCELLED"), std::string::npos) << runs;  // the run the cancelled task did not finish
  const auto again = run_tubeswarm(sweep(slow, dir / "out", "--executor slurm --runs-per-task 6"));
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("12 of 12 runs done"), std::string::npos) << again.output;
  fs::remove_all(dir);
}

// kill -9 of a sweep leaves its Slurm job running; the resume cancels it and waits for it to leave before
// submitting, so that no run runs twice at once (it once resubmitted two runs the old job still ran).
TEST_F(Slurm, AResumeAfterKillNineCancelsTheJobLeftRunningBeforeSubmitting) {
  const auto dir = test::temp_dir("slurm_kill9");
  const std::string slow = test::write_file(dir / "slow.yaml", "scene: " + test::source_path("scenes/paper_narrow.yaml") +
                                          "\nset: {simulation.dt: 0.002}\ngrid: {controller.k4: [0, 4]}\nrepetitions: 3\n");
  const pid_t pid = test::spawn_tubeswarm({"sweep", slow, "--out", (dir / "out").string(), "--executor", "slurm",
                                           "--runs-per-task", "6"});
  ASSERT_GT(pid, 0);
  for (int k = 0; k < 6000 && !fs::exists(dir / "out/status/p000-r00.json"); ++k) ::usleep(10'000);
  ASSERT_TRUE(fs::exists(dir / "out/slurm/submission-0.job"));
  ::kill(pid, SIGKILL);
  EXPECT_EQ(test::wait_exit(pid, 10), 128 + SIGKILL);
  const std::string old_job = read_file(dir / "out/slurm/submission-0.job").substr(0, read_file(dir / "out/slurm/submission-0.job").find('\n'));
  const auto again = run_tubeswarm(sweep(slow, dir / "out", "--executor slurm --runs-per-task 6"));
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("cancelling Slurm job " + old_job + ", left running by an earlier call"), std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find("6 of 6 runs done"), std::string::npos) << again.output;
  // The old job had left before the new one was submitted: its state is final, and the new one is another.
  const auto state = test::run_shell("squeue -h -j " + old_job + " --states=all -o %T 2>&1");
  EXPECT_TRUE(state.output.empty() || state.output.find("RUNNING") == std::string::npos) << state.output;
  ASSERT_TRUE(fs::exists(dir / "out/slurm/submission-1.job"));
  EXPECT_NE(read_file(dir / "out/slurm/submission-1.job"), read_file(dir / "out/slurm/submission-0.job"));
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
