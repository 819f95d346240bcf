#include "output.hpp"

#include <csignal>
#include <filesystem>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "simulation.hpp"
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

TEST(Output, SummaryHasEveryDocumentedField) {
  const Scene s = test::scene_from(test::straight_tube_yaml(6, 2, "    - positions: [[4.5, 0], [2, 0]]\n",
                                                            "simulation: {duration: 3}\n"));
  State st = initial_state(s);
  run(s, st);
  const auto j = nlohmann::json::parse(summary_json(s, st, 0.25, true));
  for (const char* key : {"scene", "controller", "tube_keeping", "u4_scaling", "u4_cap", "duration", "steps", "robots",
                          "exited", "exit_times", "min_robot_distance", "min_wall_distance", "contacts", "envelope",
                          "stalls", "amd_mean", "density_l2_error_final", "wall_seconds", "completed"})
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
}

TEST(Output, RunOutputsAreTheMetricsTheEventFilesAndTheSummary) {
  const Scene s = test::scene_from(test::straight_tube_yaml(6, 2, "    - positions: [[2, 0]]\n", "simulation: {duration: 0.5}\n"));
  State st = initial_state(s);
  run(s, st);
  const fs::path dir = test::temp_dir("outputs");
  write_run_outputs(dir.string(), s, st, 0.1, true);
  EXPECT_EQ(test::read_file(dir / "contacts.csv"), "t,step,event,kind,robot,other,wall_side,wall_segment,x,y,depth,impulse\n");
  EXPECT_EQ(test::read_file(dir / "violations.csv"), "kind,level,robot,other,start,end,start_step,end_step,worst,bound,worst_t,x,y\n");
  EXPECT_EQ(test::read_file(dir / "stalls.csv"), "robot,since,until,x,y,l\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 5);
  fs::remove_all(dir);
}

TEST(Output, PrepareOutputDirRefusesAFile) {
  const fs::path dir = test::temp_dir("prepare");
  test::write_file(dir / "f", "x");
  EXPECT_THROW(prepare_output_dir((dir / "f").string()), std::runtime_error);
  EXPECT_NO_THROW(prepare_output_dir((dir / "new" / "deeper").string()));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
