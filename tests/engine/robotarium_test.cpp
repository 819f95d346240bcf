// The Robotarium's own checks, and the paper's ground-robot experiment (scenes/robotarium_annular.yaml).
#include "engine/robotarium.hpp"

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "load/scene_error.hpp"
#include "load/scene_loader.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

// The paper: no collision, inter-robot distances above 2 r_s = 0.15 m and wall distances above r_s = 0.075 m
// over the 150 s, here on GRITSbot unicycles and on holonomic discs alike; nor would the testbed flag it.
TEST(RobotariumExperiment, IsSafeOnUnicyclesAndOnSingleIntegratorsAlike) {
  for (const char* model : {"unicycle", "single_integrator"}) {
    const Scene s = load_scene(test::source_path("scenes/robotarium_annular.yaml"), {std::string("robots.model=") + model});
    EXPECT_EQ(s.total_steps(), 4545);
    State st = initial_state(s);
    ASSERT_EQ(run(s, st), RunOutcome::Completed) << model;
    EXPECT_EQ(st.contacts_robot_robot, 0) << model;
    EXPECT_EQ(st.contacts_robot_wall, 0) << model;
    EXPECT_GT(st.min_robot_distance, 2.0 * s.robots.safety_radius) << model;
    EXPECT_GT(st.min_wall_distance, s.robots.safety_radius) << model;
    EXPECT_EQ(st.robotarium.collisions, 0) << model;
    EXPECT_EQ(st.robotarium.outside, 0) << model;
    EXPECT_EQ(st.wheels_limited, 0) << model;
    EXPECT_EQ(st.exited(), 0) << "a loop has no exit";
  }
}

TEST(RobotariumChecks, FlagPointsAheadCloserThanTheCollisionDistanceAndCentresOffTheArena) {
  const Scene s = load_scene(test::source_path("scenes/robotarium_annular.yaml"));
  State st = initial_state(s);
  st.robotarium = {};
  // Robots 0 and 1 face each other 0.18 m apart: their points 0.025 m ahead are 0.13 m apart, under 0.135.
  st.centre.col(0) = Vec2(0.0, 0.0);
  st.heading[0] = 0.0;
  st.centre.col(1) = Vec2(0.18, 0.0);
  st.heading[1] = M_PI;
  st.centre.col(2) = Vec2(1.7, 0.0);  // off the arena's right edge at x = 1.6
  check_robotarium(s.arena, st.centre, st.heading, st.active, st.robotarium);
  EXPECT_EQ(st.robotarium.collisions, 1);
  EXPECT_EQ(st.robotarium.collision_steps, 1);
  EXPECT_EQ(st.robotarium.outside, 1);
  EXPECT_NEAR(st.robotarium.closest, 0.13, 1e-12);
  st.heading[1] = 0.0;  // now both face +x: 0.18 m apart, no collision
  check_robotarium(s.arena, st.centre, st.heading, st.active, st.robotarium);
  EXPECT_EQ(st.robotarium.collisions, 1);
  EXPECT_EQ(st.robotarium.collision_steps, 1);
}

TEST(Arena, MustHoldTheTubeAndTheChecksAtMostFiftyRobots) {
  const std::string tube = "tube:\n  curve:\n    - line: {from: [0, 0], to: [3, 0]}\n  radius: 0.3\n";
  const std::string one = "robots:\n  safety_radius: 0.075\n  avoidance_radius: 0.12\n  placement:\n    - positions: [[0.5, 0]]\n";
  EXPECT_EQ(test::scene_refusal(tube + one + "arena: {from: [-1, -1], to: [4, 1]}\n"), "");
  EXPECT_NE(test::scene_refusal(tube + one + "arena: {from: [-1, -1], to: [2, 1]}\n").find("outside the arena"), std::string::npos);
  EXPECT_NE(test::scene_refusal(tube + one + "arena: {from: [0, 0], to: [0, 1]}\n").find("differs from 'from'"), std::string::npos);
  const std::string many =
      "robots:\n  safety_radius: 0.075\n  avoidance_radius: 0.12\n  placement:\n"
      "    - grid: {origin: [0.2, -0.1], rows: 2, columns: 13, spacing: 0.2}\n";  // 26 robots
  const std::string big_tube = "tube:\n  curve:\n    - line: {from: [0, 0], to: [8, 0]}\n  radius: 0.3\n";
  EXPECT_EQ(test::scene_refusal(big_tube + many + "arena: {from: [-1, -1], to: [9, 1], robotarium_checks: true}\n"), "");
  std::string more = many;
  more.replace(more.find("columns: 13"), 11, "columns: 26");  // 52 robots
  EXPECT_NE(test::scene_refusal(big_tube + more + "arena: {from: [-1, -1], to: [9, 1], robotarium_checks: true}\n")
                .find("the Robotarium holds at most 50 robots"),
            std::string::npos);
}

}  // namespace
}  // namespace tubeswarm
