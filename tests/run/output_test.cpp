#include "base/file_system.hpp"
#include "run/output.hpp"

#include <csignal>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>

#include <sys/resource.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/simulation.hpp"
#include "observers.hpp"
#include "run/csv_tables.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

TEST(Output, AtomicWriteReplacesTheFileAndLeavesNoTemporary) {
  const fs::path dir = test::temp_dir("atomic");
  write_atomically((dir / "a.txt").string(), "first");
  write_atomically((dir / "a.txt").string(), "second");
  EXPECT_EQ(test::read_file(dir / "a.txt"), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  EXPECT_THROW(write_atomically((dir / "missing" / "a.txt").string(), "x"), std::runtime_error);
  fs::remove_all(dir);
}

// A write that fails midway: the file size limit (RLIMIT_FSIZE) stops the temporary file at 4 KiB, in a child
// process so that the limit stays there. A plain fopen/fwrite of the file would leave it truncated.
TEST(Output, AWriteThatFailsMidwayLeavesThePreviousFileIntactAndNoTemporary) {
  const fs::path dir = test::temp_dir("midway");
  const std::string path = (dir / "summary.json").string();
  write_atomically(path, "previous");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // a write beyond the limit then fails with EFBIG instead of killing us
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      write_atomically(path, std::string(1 << 20, 'x'));
    } catch (const std::runtime_error&) {
      std::_Exit(0);  // refused, as it should be
    }
    std::_Exit(1);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the failed write was not reported";
  EXPECT_EQ(test::read_file(path), "previous");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "a temporary was left";
  fs::remove_all(dir);
}

TEST(Output, ThroughputFollowsTheExitsAndUntilAllExitedEndsTheRunAtTheLastOne) {
  // Three robots 4 m apart at k1 = 2 m/s on a 17 m tube: they leave about 2 s apart, the last near 8.25 s.
  const std::string yaml = test::straight_tube_yaml(17, 2, "    - positions: [[0.5, 0], [4.5, 0], [8.5, 0]]\n",
                                                    "simulation: {duration: 30, until: all_exited}\n"
                                                    "controller: {type: baseline}\noutput: {exit_rate_window: 4}\n");
  const Scene s = test::scene_from(yaml);
  State st = initial_state(s);
  test::RowLog log;
  run(s, st, {&log});
  ASSERT_EQ(st.exited(), 3);
  const auto j = nlohmann::json::parse(summary_json(s, st, 0.0, true));
  const auto& t = j["throughput"];
  std::vector<double> exits = j["exit_times"];
  EXPECT_NEAR(exits[2], 8.25, 0.05);
  EXPECT_DOUBLE_EQ(st.time, exits[2]) << "the run ends at the step the last robot leaves";
  EXPECT_EQ(t["ended"], "all_exited");
  EXPECT_DOUBLE_EQ(t["time_to_50"].get<double>(), exits[1]);  // 2 of 3 robots: 50 % rounded up
  EXPECT_DOUBLE_EQ(t["time_to_90"].get<double>(), exits[2]);
  EXPECT_DOUBLE_EQ(t["makespan"].get<double>(), exits[2]);
  EXPECT_NEAR(t["mean_exit_time"].get<double>(), (exits[0] + exits[1] + exits[2]) / 3.0, 1e-12);
  EXPECT_NEAR(t["exit_rate_mean"].get<double>(), 3.0 / st.time, 1e-12);
  EXPECT_DOUBLE_EQ(t["exit_rate_max"].get<double>(), 2.0 / 4.0);  // exits 2 s apart: two in any 4 s window
  ASSERT_FALSE(log.rows.empty());
  EXPECT_EQ(log.rows.back().in_tube, 0);  // the last step has its row
  // With the tube empty the density error is undefined, as AMD is: NaN, never a 0 that averages in.
  EXPECT_TRUE(std::isnan(log.rows.back().density_l2_error));
  EXPECT_TRUE(std::isnan(log.rows.back().amd));
  EXPECT_TRUE(j["density_l2_error_final"].is_null());
  EXPECT_DOUBLE_EQ(log.rows.back().t, st.time);

  // Cut short at 7 s: the makespan is not reached, and says so with null.
  const Scene shorter = test::scene_from(test::straight_tube_yaml(17, 2, "    - positions: [[0.5, 0], [4.5, 0], [8.5, 0]]\n",
                                                            "simulation: {duration: 7}\ncontroller: {type: baseline}\n"));
  State partial = initial_state(shorter);
  run(shorter, partial);
  const auto k = nlohmann::json::parse(summary_json(shorter, partial, 0.0, true));
  EXPECT_EQ(partial.exited(), 2);
  EXPECT_TRUE(k["throughput"]["makespan"].is_null());
  EXPECT_TRUE(k["throughput"]["time_to_90"].is_null());
  EXPECT_FALSE(k["throughput"]["time_to_50"].is_null());
  EXPECT_EQ(k["throughput"]["ended"], "duration");
}

// u4_scaling and u4_cap only where the controller reads them: the baseline has no flow-adaptive u4.
TEST(Output, TheSummaryLeavesOutWhatTheControllerDoesNotRead) {
  const Scene s = test::scene_from(test::straight_tube_yaml(6, 2, "    - positions: [[2, 0]]\n",
                                                            "controller: {type: baseline, u4_cap: 0.5}\nsimulation: {duration: 0.1}\n"));
  State st = initial_state(s);
  run(s, st);
  const auto j = nlohmann::json::parse(summary_json(s, st, 0.0, true));
  EXPECT_FALSE(j.contains("u4_scaling"));
  EXPECT_FALSE(j.contains("u4_cap"));
  EXPECT_FALSE(j.contains("plugin"));
  EXPECT_EQ(j["commands_held_to_v_max"], 0);
}

TEST(Output, SummaryHasEveryDocumentedField) {
  const Scene s = test::scene_from(test::straight_tube_yaml(6, 2, "    - positions: [[4.5, 0], [2, 0]]\n",
                                                            "simulation: {duration: 3}\n"));
  State st = initial_state(s);
  run(s, st);
  const auto j = nlohmann::json::parse(summary_json(s, st, 0.25, true));
  for (const char* key : {"scene", "controller", "tube_keeping", "u4_scaling", "u4_cap", "duration", "steps", "robots",
                          "exited", "exit_times", "min_robot_distance", "min_wall_distance", "contacts", "envelope",
                          "stalls", "amd_mean", "density_l2_error_final", "wall_seconds", "completed", "throughput",
                          "safety_filter"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"robot_robot", "robot_wall", "ended", "deepest", "file"}) EXPECT_TRUE(j["contacts"].contains(key)) << key;
  for (const char* key : {"margin", "breaches", "near_misses", "worst", "file"}) EXPECT_TRUE(j["envelope"].contains(key)) << key;
  for (const char* key : {"count", "at_end", "longest", "file"}) EXPECT_TRUE(j["stalls"].contains(key)) << key;
  EXPECT_FALSE(j["contacts"].contains("events")) << "every event is in contacts.csv, none capped in the summary";
  EXPECT_EQ(j["robots"], 2);
  EXPECT_EQ(j["exited"], 2);  // both reach l = 6 within 3 s at k1 = 2 m/s
  ASSERT_EQ(j["exit_times"].size(), 2u);
  EXPECT_LT(j["exit_times"][0].get<double>(), j["exit_times"][1].get<double>());
  EXPECT_EQ(j["contacts"]["robot_robot"], 0);
  EXPECT_EQ(j["completed"], true);
  // The run's own minima apart from the placement at t = 0, which is where these two are closest.
  ASSERT_TRUE(j.contains("after_start"));
  EXPECT_DOUBLE_EQ(j["min_robot_distance"].get<double>(), 2.5);
  EXPECT_GT(j["after_start"]["min_robot_distance"].get<double>(), 2.5);
}

TEST(Output, RunOutputsAreTheMetricsTheEventFilesAndTheSummary) {
  const Scene s = test::scene_from(test::straight_tube_yaml(6, 2, "    - positions: [[2, 0]]\n", "simulation: {duration: 0.5}\n"));
  const fs::path dir = test::temp_dir("outputs");
  State st = initial_state(s);
  RunFiles files(dir.string());
  run(s, st, {&files});
  files.publish(s, st, 0.1, true);
  const std::string metrics = test::read_file(dir / "metrics.csv");
  EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 1 + 6) << "the header and a row every 0.1 s from 0";
  EXPECT_EQ(test::read_file(dir / "contacts.csv"), "t,step,event,kind,robot,other,wall_side,wall_segment,x,y,depth,impulse\n");
  EXPECT_EQ(test::read_file(dir / "violations.csv"), "kind,level,robot,other,start,end,start_step,end_step,worst,bound,worst_t,x,y\n");
  EXPECT_EQ(test::read_file(dir / "stalls.csv"), "robot,since,until,x,y,l\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 5);  // no .tubeswarm: not a command's folder
  fs::remove_all(dir);
}

TEST(Output, PrepareOutputDirRefusesAFile) {
  const fs::path dir = test::temp_dir("prepare");
  test::write_file(dir / "f", "x");
  EXPECT_THROW(prepare_output_dir((dir / "f").string()), std::runtime_error);
  EXPECT_NO_THROW(prepare_output_dir((dir / "new" / "deeper").string()));
  fs::remove_all(dir);
}

// Rows stream out as they are recorded, through the run loop's observers and never the state: before each
// step metrics.csv's temporary holds its header and every row so far, and the published file is the whole
// table that a run without files records.
TEST(RunFiles, RowsStreamAsRecordedAndThePublishedFileIsTheWholeTable) {
  const Scene s = test::scene_from(test::straight_tube_yaml(20, 2, "    - positions: [[2, 0], [3.2, 0]]\n",
                                                            "simulation: {duration: 6}\noutput: {every: 1}\n"));
  State whole = initial_state(s);
  test::RowLog whole_rows;
  run(s, whole, {&whole_rows});
  ASSERT_EQ(whole_rows.rows.size(), 601u);
  const fs::path dir = test::temp_dir("stream");
  State streamed = initial_state(s);
  {
    RunFiles files(dir.string());
    test::RowLog seen;
    long checked = 0, behind = 0;
    test::BeforeEachStep watch([&](State&) {
      const std::string tmp = test::read_file(dir / ("metrics.csv.tmp." + std::to_string(::getpid())));
      behind += static_cast<size_t>(std::count(tmp.begin(), tmp.end(), '\n')) != seen.rows.size() + 1;
      ++checked;
      return true;
    });
    run(s, streamed, {&files, &seen, &watch});
    EXPECT_EQ(checked, 600);
    EXPECT_EQ(behind, 0) << "steps before which the file did not hold every row recorded so far";
    files.publish(s, streamed, 0.1, true);
  }
  EXPECT_EQ(test::read_file(dir / "metrics.csv"), metrics_csv(whole_rows.rows));
  EXPECT_EQ(streamed.metrics_totals.rows, static_cast<long>(whole_rows.rows.size()));
  EXPECT_EQ(streamed.metrics_totals.amd_mean(), amd_mean(whole_rows.rows, s.output.amd_window_start))
      << "the same sum, bit for bit";
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  fs::remove_all(dir);
}

TEST(RunFiles, AnUnpublishedRunLeavesNoTemporaries) {
  const fs::path dir = test::temp_dir("unpublished");
  { RunFiles files(dir.string()); }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

// A long run's memory does not grow with its length: 100,000 rows of metrics stay on disk, not in memory.
TEST(RunFiles, MemoryDoesNotGrowWithTheRunsLength) {
  const fs::path dir = test::temp_dir("long_run");
  const std::string scene = test::write_file(dir / "s.yaml", test::straight_tube_yaml(
      2000, 2, "    - positions: [[2, 0], [3.2, 0]]\n", "controller: {k1: 0.01}\noutput: {every: 1}\n"));
  auto peak_kb = [&](const std::string& duration) {
    // Without AddressSanitizer's quarantine, which keeps freed memory for a while by design.
    const test::CommandResult r = test::run_shell("ASAN_OPTIONS=\"$ASAN_OPTIONS:quarantine_size_mb=0\" /usr/bin/time -f 'peak %M' '" +
                                                  std::string(TUBESWARM_EXE) + "' run '" +
                                                  scene + "' --out '" + (dir / "out").string() + "' --duration " +
                                                  duration + " -q 2>&1");
    EXPECT_EQ(r.status, 0) << r.output;
    return std::stol(r.output.substr(r.output.rfind("peak ") + 5));
  };
  const long short_run = peak_kb("10"), long_run = peak_kb("1000");  // 1,000 rows, then 100,000
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(*std::make_unique<std::ifstream>(dir / "out" / "metrics.csv")),
                       std::istreambuf_iterator<char>(), '\n'), 100002);
  EXPECT_LT(long_run - short_run, 3000) << "kB more at 100,000 rows than at 1,000 (they took 7 MB in memory before)";
  fs::remove_all(dir);
}

// One command at a time in a folder, and only into a folder that is tubeswarm's.
TEST(OutputFolder, LocksRefusesForeignResultsAndClearsItsOwn) {
  const fs::path dir = test::temp_dir("folder");
  const std::string out = (dir / "out").string();
  {
    const OutputFolder held(out, 0.0);
    try {
      const OutputFolder second(out, 0.0);
      ADD_FAILURE() << "a second holder was let in";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("is in use by another tubeswarm (pid " + std::to_string(::getpid()) + ")"),
                std::string::npos) << e.what();
    }
  }
  for (const char* name : {"video.mp4", "summary.json", "metrics.csv.tmp.4242", "video.mp4.partial", "notes.txt"})
    test::write_file(dir / "out" / name, "old");
  fs::create_directories(dir / "out" / "frames");
  test::write_file(dir / "out" / "frames" / "frame_00000.png", "old");
  { const OutputFolder again(out, 0.0); }
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir / "out")) left.push_back(entry.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{".tubeswarm", "notes.txt"})) << "what is not tubeswarm's stays";

  const std::string foreign = (dir / "foreign").string();
  fs::create_directories(dir / "foreign");
  test::write_file(dir / "foreign" / "summary.json", "{}");
  EXPECT_THROW(OutputFolder(foreign, 0.0), std::runtime_error);
  EXPECT_EQ(test::read_file(dir / "foreign" / "summary.json"), "{}");
  EXPECT_FALSE(fs::exists(dir / "foreign" / ".tubeswarm"));
  EXPECT_THROW(OutputFolder(out, 1e30), std::runtime_error) << "more than any disk has free";
  fs::remove_all(dir);
}

// Two runs started at once into one folder: one runs, the other is refused, never a mix of the two.
TEST(OutputFolder, TwoRunsAtOnceNeverMixTheirFiles) {
  const fs::path dir = test::temp_dir("race");
  const std::string scene = test::write_file(dir / "s.yaml", test::straight_tube_yaml(20, 2, "    - positions: [[2, 0]]\n",
                                                                                        "simulation: {duration: 3}\n"));
  const std::string cmd = "'" + std::string(TUBESWARM_EXE) + "' run '" + scene + "' --out '" + (dir / "out").string() + "' -q";
  for (int attempt = 0; attempt < 5; ++attempt) {
    const test::CommandResult r = test::run_shell("(" + cmd + " --duration 3 2>&1; echo \"first $?\") & (" + cmd +
                                                  " --duration 2 2>&1; echo \"second $?\") & wait");
    const bool first = r.output.find("first 0") != std::string::npos, second = r.output.find("second 0") != std::string::npos;
    EXPECT_TRUE(first || second) << r.output;
    if (!(first && second)) EXPECT_NE(r.output.find("is in use by another tubeswarm"), std::string::npos) << r.output;
    // Whichever ran last, its summary and its metrics are of one run.
    const auto summary = nlohmann::json::parse(test::read_file(dir / "out" / "summary.json"));
    const std::string csv = test::read_file(dir / "out" / "metrics.csv");
    const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    EXPECT_DOUBLE_EQ(std::stod(last.substr(0, last.find(','))), summary.at("t_reached").get<double>());
  }
  fs::remove_all(dir);
}

// A write that fails after the work began (here a file size limit, as a full disk does): exit status 4,
// nothing published, no temporaries.
TEST(RunFiles, AWriteFailureAfterTheWorkExitsFourAndPublishesNothing) {
  const fs::path dir = test::temp_dir("full");
  const std::string scene = test::write_file(dir / "s.yaml", test::straight_tube_yaml(20, 2, "    - positions: [[2, 0]]\n",
                                                                                        "output: {every: 1}\n"));
  const test::CommandResult r = test::run_shell("bash -c \"trap '' XFSZ; ulimit -f 8; exec '" + std::string(TUBESWARM_EXE) +
                                                "' run '" + scene + "' --out '" + (dir / "out").string() +
                                                "' --duration 30 -q\" 2>&1");
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("metrics.csv failed: File too large; the run's files were taken back, nothing was published"),
            std::string::npos) << r.output;
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir / "out")) left.push_back(entry.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{".tubeswarm"});
  fs::remove_all(dir);
}

// dt = 0.001 for 999,999 s with a row every step: 10^9 rows, about 200 GB of metrics.csv. Refused before the
// run where the disk has less free (it once ran out of memory instead); rows stream, so memory is no limit.
TEST(OutputFolder, ARunWhoseMetricsCannotFitIsRefusedUpFront) {
  const Scene s = test::scene_from(test::straight_tube_yaml(20, 2, "    - positions: [[2, 0]]\n",
                                                            "simulation: {dt: 0.001, duration: 999999}\noutput: {every: 1}\n"));
  EXPECT_NEAR(expected_output_bytes(s), 200.0 * 999999000.0, 1e3);
  const fs::path dir = test::temp_dir("no_room");
  struct statvfs info {};
  ASSERT_EQ(::statvfs(dir.c_str(), &info), 0);
  if (static_cast<double>(info.f_bavail) * info.f_frsize > expected_output_bytes(s)) GTEST_SKIP() << "this disk has 200 GB free";
  try {
    const OutputFolder folder(dir.string(), expected_output_bytes(s));
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("MB free, and this run's metrics.csv needs up to 2e+05 MB"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// The loader refuses text that is not UTF-8; should some still reach the summary, it is replaced, never
// thrown after the run (which once left metrics.csv and no summary.json).
TEST(Output, ASummaryNeverFailsOnText) {
  Scene s = test::scene_from(test::straight_tube_yaml(6, 2, "    - positions: [[2, 0]]\n", "simulation: {duration: 0.1}\n"));
  s.name = "caf\xE9";
  State st = initial_state(s);
  const auto j = nlohmann::json::parse(summary_json(s, st, 0.0, true));
  EXPECT_EQ(j.at("scene"), "caf\xEF\xBF\xBD") << "U+FFFD in place of the bad byte";
}

}  // namespace
}  // namespace tubeswarm
