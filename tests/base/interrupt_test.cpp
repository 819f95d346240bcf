// Interrupted and faulted runs leave outputs that say exactly how far they got.
#include <csignal>
#include <filesystem>
#include <sstream>
#include <thread>

#include <spawn.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/interrupt.hpp"
#include "engine/metrics.hpp"
#include "run/csv_tables.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

// Starts `tubeswarm run SCENE --out DIR -q`, sends `signo` `delay` after the run began, and returns its exit
// status. The run has begun when its streamed metrics.csv holds the row of t = 0 (written as the first step
// starts); loading and building the state take seconds under the sanitizers.
int run_and_signal(const std::string& scene, const fs::path& out, int signo, std::chrono::milliseconds delay) {
  const std::string exe = TUBESWARM_EXE, dir = out.string();
  std::vector<std::string> args{exe, "run", scene, "--out", dir, "-q"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  test::KillOnExit reaper{pid};  // a failed wait leaves no process behind
  auto begun = [&] {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(out, ec))
      if (entry.path().filename().string().rfind("metrics.csv.tmp.", 0) == 0 &&
          fs::file_size(entry.path(), ec) > std::string(kMetricsColumns).size() + 1)
        return true;
    return false;
  };
  const ::testing::AssertionResult started = test::await(begun, "the row of t = 0 in metrics.csv", 60, pid);
  EXPECT_TRUE(started);
  if (!started) return -1;
  std::this_thread::sleep_for(delay);  // where in the run the signal lands: the test's parameter, not a wait
  kill(pid, signo);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status)) << "it must exit, not die by the signal";
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Every line of metrics.csv is a whole row: the header's 13 fields, times increasing, none past t_reached.
void expect_whole_rows(const fs::path& csv, double t_reached) {
  std::istringstream in(test::read_file(csv));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line.rfind("t,in_tube,exited", 0), 0u);
  double last = -1.0;
  int rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 12) << line;
    const double t = std::stod(line.substr(0, line.find(',')));
    EXPECT_GT(t, last);
    EXPECT_LE(t, t_reached + 1e-9);
    last = t;
    ++rows;
  }
  EXPECT_GE(rows, 1);
}

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, AfterASecondLeavesParseableOutputsMarkedIncomplete) {
  const int signo = GetParam();
  const fs::path dir = test::temp_dir("signal");
  const int status = run_and_signal(test::source_path("scenes/wide_10k.yaml"), dir / "out", signo,
                                    std::chrono::milliseconds(1000));
  EXPECT_EQ(status, 128 + signo);
  const auto summary = nlohmann::json::parse(test::read_file(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["completed"], false);
  EXPECT_EQ(summary["stopped_by"], signo == SIGINT ? "SIGINT" : "SIGTERM");
  const double t = summary["t_reached"].get<double>();
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 60.0);
  expect_whole_rows(dir / "out" / "metrics.csv", t);
  for (const auto& entry : fs::directory_iterator(dir / "out"))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "left behind: " << entry.path();
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM"); });

class EveryStopSignal : public ::testing::TestWithParam<int> {};

// The rest of docs/reliability.md's signal table, each sent as a user, a terminal, a scheduler or a limit
// would: the clean stop SIGINT gets, named in summary.json. A run of 300 robots, which lasts seconds.
TEST_P(EveryStopSignal, StopsTheRunCleanlyAndNamesTheSignal) {
  const int signo = GetParam();
  const fs::path dir = test::temp_dir("stop_signal");
  std::string text = test::read_file(test::source_path("scenes/wide_10k.yaml"));
  text.replace(text.find("\nrobots:"), 8, "\nrobots:\n  limit: 300");
  const std::string scene = test::write_file(dir / "s.yaml", text);
  EXPECT_EQ(run_and_signal(scene, dir / "out", signo, std::chrono::milliseconds(200)), 128 + signo);
  const auto summary = nlohmann::json::parse(test::read_file(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["completed"], false);
  EXPECT_EQ(summary["stopped_by"], signal_name(signo));
  for (const auto& entry : fs::directory_iterator(dir / "out"))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "left behind: " << entry.path();
  fs::remove_all(dir);
}

// The signals whose default action ends a process (signal(7): "Term" and "Core") that a user, a terminal, a
// scheduler or a limit sends, written here from the manual rather than read from kStopSignals, so that a
// signal dropped from the code's list fails its test. SIGINT and SIGTERM have tests of their own above;
// SIGPIPE and SIGXFSZ are failed writes (WriteSignals); the faults (SIGSEGV, ...) are not stops.
std::vector<int> other_stop_signals() {
  return {SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, SIGPWR, SIGIO, SIGSTKFLT};
}

INSTANTIATE_TEST_SUITE_P(Signals, EveryStopSignal, ::testing::ValuesIn(other_stop_signals()),
                         [](const auto& info) { return signal_name(info.param).substr(3); });

// A file-size limit (ulimit -f) raises SIGXFSZ at the write that passes it, with no trap set by the shell:
// the write fails instead, and the run ends as every failed write does (exit 4, no temporaries).
TEST(WriteSignals, AFileSizeLimitIsAFailedWriteNotADeath) {
  const fs::path dir = test::temp_dir("xfsz");
  const std::string scene = test::write_file(dir / "s.yaml", test::straight_tube_yaml(20, 2, "    - positions: [[2, 0]]\n",
                                                                                        "output: {every: 1}\n"));
  const test::CommandResult r = test::run_shell("bash -c \"ulimit -f 8; exec '" + std::string(TUBESWARM_EXE) + "' run '" +
                                                scene + "' --out '" + (dir / "out").string() + "' --duration 30 -q\" 2>&1");
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  for (const auto& entry : fs::directory_iterator(dir / "out"))
    EXPECT_EQ(entry.path().filename().string(), ".tubeswarm") << "left behind: " << entry.path();
  // A closed pipe on stdout (| head) ends nothing: the work is done and published.
  const test::CommandResult piped = test::run_shell("'" + std::string(TUBESWARM_EXE) + "' run '" + scene + "' --out '" +
                                                    (dir / "piped").string() + "' --duration 5 | true");
  EXPECT_TRUE(fs::exists(dir / "piped/summary.json")) << piped.output;
  fs::remove_all(dir);
}

TEST(RuntimeFault, ANonFiniteVelocityStopsTheRunNamingRobotStepAndStage) {
  const fs::path dir = test::temp_dir("fault");
  // k2 = 1e308 overflows u2 between two robots within r_s + r_a of each other.
  const std::string scene = test::write_file(dir / "nan.yaml", test::straight_tube_yaml(
      20, 2, "    - positions: [[2, 0], [3.1, 0]]\n", "controller: {k2: 1e308}\n"));
  const test::CommandResult r = test::run_tubeswarm("run " + scene + " --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("the run stopped at step 0 (t = 0 s) in the control stage: robot 0: its safe-navigation term u1 + u2 + u3 is not finite"),
            std::string::npos) << r.output;
  const auto summary = nlohmann::json::parse(test::read_file(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["completed"], false);
  EXPECT_EQ(summary["fault"]["stage"], "control");
  EXPECT_EQ(summary["fault"]["robot"], 0);
  EXPECT_EQ(summary["fault"]["step"], 0);
  expect_whole_rows(dir / "out" / "metrics.csv", 0.0);
  fs::remove_all(dir);
}

// A FIFO that never delivers blocks in open(); SIGINT and SIGTERM still end it (the handler has no
// SA_RESTART), with the usual 128 + signal and nothing written.
TEST(Interrupt, AFifoThatNeverDeliversDoesNotBlockTheSignal) {
  const fs::path dir = test::temp_dir("fifo");
  const std::string fifo = (dir / "scene.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const int signo : {SIGINT, SIGTERM}) {
    const pid_t pid = test::spawn_tubeswarm({"run", fifo, "--out", (dir / "out").string()});
    ASSERT_GT(pid, 0);
    test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
    ASSERT_TRUE(test::await([&] { return test::in_system_call(pid, SYS_openat); }, "tubeswarm blocked opening the FIFO", 30, pid));
    kill(pid, signo);
    EXPECT_EQ(test::wait_exit(pid, 5.0), 128 + signo) << "-1: still blocked 5 s after the signal";
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
  fs::remove_all(dir);
}

// bench stops on SIGINT and SIGTERM like every other command: 128 + signal, no figures.
TEST(Interrupt, BenchStopsOnTheSignal) {
  for (const int signo : {SIGINT, SIGTERM}) {
    const pid_t pid = test::spawn_tubeswarm({"bench", test::source_path("scenes/wide_10k.yaml"), "--steps", "2000"});
    ASSERT_GT(pid, 0);
    test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
    // Loading wide_10k takes 0.08 s of CPU in the release build (`/usr/bin/time tubeswarm validate`): 3 s is
    // past it, into the steps (which print nothing), with a margin of almost forty times for the sanitizers.
    ASSERT_TRUE(test::await([&] { return test::cpu_seconds(pid) >= 3.0; }, "bench's first 3 s of CPU", 120, pid));
    kill(pid, signo);
    EXPECT_EQ(test::wait_exit(pid, 10.0), 128 + signo) << "-1: still running 10 s after the signal";
  }
}

// Placing a million robots at random takes tens of seconds: a signal stops it there, with nothing written.
// A short, wide tube: building a 5 km one alone takes 13 s under the sanitizers (0.7 s without).
TEST(Interrupt, StopsLongPlacementWhileLoading) {
  const fs::path dir = test::temp_dir("placing");
  const std::string scene = test::write_file(dir / "million.yaml",
      "tube:\n  curve:\n    - line: {from: [0, 0], to: [500, 0]}\n  radius: 2000\n"
      "robots:\n  placement:\n    - random: {count: 1000000}\n");
  const pid_t pid = test::spawn_tubeswarm({"run", scene, "--out", (dir / "out").string()});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  // Reading the scene and building the tube take 0.06 s of CPU in the release build (the same scene with
  // 1,000 robots, `/usr/bin/time tubeswarm validate`); 3 s of CPU is the placement, tens of seconds in all.
  ASSERT_TRUE(test::await([&] { return test::cpu_seconds(pid) >= 3.0; }, "3 s of placing robots", 120, pid));
  kill(pid, SIGTERM);
  EXPECT_EQ(test::wait_exit(pid, 30.0), 128 + SIGTERM) << "-1: still loading 30 s after SIGTERM";
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
