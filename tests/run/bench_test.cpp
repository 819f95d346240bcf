// tubeswarm bench's run and Box2D-only replay (src/run/bench.cpp) on a changing population: the replay adds
// the bodies of robots that enter and removes those that leave, a recycled robot doing both in one step.
#include "run/bench.hpp"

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

}  // namespace
}  // namespace tubeswarm
