// The placement's headings (a Robotarium script's initial poses) and the arena check of the swarm at t = 0.
#include "load/placement_reader.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

constexpr const char* kUnicycles = "  model: unicycle\n  body_radius: 0.1\n  safety_radius: 0.2\n";

TEST(PlacementReader, UnicyclesStartAtTheHeadingsGivenInDegreesElseAlongTheTangent) {
  const std::string yaml = test::straight_tube_yaml(20, 2,
                                                    "    - positions: [[2, 0], [4, 1]]\n      headings: [90, -45]\n"
                                                    "    - positions: [[6, 0]]\n",
                                                    kUnicycles);
  const Scene scene = test::scene_from(yaml);
  ASSERT_EQ(scene.initial_headings.size(), 3u);
  EXPECT_DOUBLE_EQ(scene.initial_headings[0], std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(scene.initial_headings[1], -std::numbers::pi / 4);
  EXPECT_TRUE(std::isnan(scene.initial_headings[2]));
  const State s = initial_state(scene);
  EXPECT_DOUBLE_EQ(s.heading[0], std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(s.heading[1], -std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(s.heading[2], 0.0);  // the tangent of a line along +x
  // The controlled point lies lookahead ahead along the heading given: straight up for robot 0.
  EXPECT_NEAR(s.pos(0, 0), 2.0, 1e-12);
  EXPECT_NEAR(s.pos(1, 0), 0.05, 1e-12);
}

TEST(PlacementReader, HeadingsAreRefusedWhereNoneCanApply) {
  EXPECT_NE(test::scene_refusal(test::straight_tube_yaml(20, 2, "    - positions: [[2, 0]]\n      headings: [0]\n")).find(
                "robots.model single_integrator has no heading"),
            std::string::npos);
  EXPECT_NE(test::scene_refusal(test::straight_tube_yaml(
                20, 2, "    - positions: [[2, 0], [4, 0]]\n      headings: [0]\n", kUnicycles)).find(
                "expected a list of 2 headings in degrees"),
            std::string::npos);
  EXPECT_NE(test::scene_refusal(test::straight_tube_yaml(
                20, 2, "    - grid: {origin: [2, 0], rows: 1, columns: 2, spacing: 1}\n      headings: [0, 0]\n",
                kUnicycles)).find("headings are given with positions only"),
            std::string::npos);
  EXPECT_NE(test::scene_refusal(test::straight_tube_yaml(
                20, 2, "    - positions: [[2, 0]]\n      headings: [1e9]\n", kUnicycles)).find("within +-3600"),
            std::string::npos);
}

TEST(PlacementReader, ARobotWhoseBodyLeavesTheArenaIsRefused) {
  // The arena ends where the tube begins: a body at l = 0.3 m is in the tube and overhangs the arena's edge.
  const std::string arena = "arena: {from: [0, -3], to: [20, 3]}\n";
  EXPECT_EQ(test::scene_refusal(test::straight_tube_yaml(20, 2, "    - positions: [[2, 0]]\n", arena)), "");
  const std::string off = test::scene_refusal(test::straight_tube_yaml(20, 2, "    - positions: [[0.3, 0]]\n", arena));
  EXPECT_NE(off.find("is not on the arena"), std::string::npos) << off;
}

}  // namespace
}  // namespace tubeswarm
