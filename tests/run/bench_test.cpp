// tubeswarm bench's run and Box2D-only replay (src/run/bench.cpp) on a changing population: the replay adds
// the bodies of robots that enter and removes those that leave, a recycled robot doing both in one step.
#include "run/bench.hpp"

#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

TEST(Bench, ReplaysArrivalsAndRecycledRobotsAsTheRunHadThem) {
  const Scene fed = test::scene_from(
      "tube:\n  curve:\n    - line: {from: [0, 0], to: [12, 0]}\n  radius: 3\n"
      "robots:\n  placement:\n    - positions: [[2, -1.5], [2, 1.5]]\n  inflow: {rate: 2}\n  recycle: true\n"
      "simulation: {duration: 20}\n");
  // The run itself, counted here: robot-steps in the tube and exits.
  State st = initial_state(fed);
  double robot_steps = 0;
  for (long k = 0; k < fed.total_steps(); ++k) {
    robot_steps += static_cast<double>(st.active.size());
    step(fed, st);
  }
  ASSERT_GT(st.inflow.totals.recycled, 5) << "robots went round more than once";
  const BenchResult r = bench_scene(fed, 0);
  EXPECT_EQ(r.steps, fed.total_steps());
  EXPECT_FALSE(r.fault);
  EXPECT_DOUBLE_EQ(r.robot_steps, robot_steps);
  EXPECT_EQ(r.exited, st.exited());
  EXPECT_GT(r.box2d_only_seconds, 0.0) << "the replay ran";
}

// tools/run_floor.sh measures each part of the floor and prints a row of figures whose floor is the sum of
// start, load and Box2D alone, and whose ratio is run over floor (from the printed figures, to rounding);
// a short spin test, which only reports.
TEST(Bench, RunFloorToolPrintsTheRunBesideTheSumOfItsFloor) {
  const std::filesystem::path dir = test::temp_dir("run_floor");
  const std::string scene = test::write_file(
      dir / "short.yaml",
      test::straight_tube_yaml(60, 3, "    - grid: {origin: [2, -1.5], rows: 3, columns: 4, spacing: [1.5, 1.5]}\n",
                               "simulation: {duration: 10}\n"));
  const test::CommandResult r =
      test::run_shell("SPIN_ITERATIONS=1000 " + test::source_path("tools/run_floor.sh") + " -n 2 " + TUBESWARM_EXE + " '" + scene + "' 2>&1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("| executable | run | start (--help) | load (validate - start) | Box2D alone | floor | run / floor |"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("medians of 2 rounds"), std::string::npos) << r.output;
  const std::regex row("\\| [^|]*tubeswarm \\| ([0-9.]+) \\([0-9.]+-[0-9.]+\\) \\| ([0-9.]+) \\([0-9.]+-[0-9.]+\\) \\| (-?[0-9.]+) \\| "
                       "([0-9.]+) \\([0-9.]+-[0-9.]+\\) \\| ([0-9.]+) \\| ([0-9.]+) \\|");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, row)) << r.output;
  const double run = std::stod(m[1]), start = std::stod(m[2]), load = std::stod(m[3]), box2d = std::stod(m[4]);
  const double floor = std::stod(m[5]), ratio = std::stod(m[6]);
  EXPECT_GT(run, 0.0);
  EXPECT_GT(start, 0.0);
  EXPECT_GT(box2d, 0.0) << "Box2D alone was measured, not assumed";
  EXPECT_NEAR(floor, start + load + box2d, 0.16);  // each printed to 0.1 ms
  EXPECT_NEAR(ratio, run / floor, 0.01 + 0.1 / floor + 0.1 * run / (floor * floor));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
