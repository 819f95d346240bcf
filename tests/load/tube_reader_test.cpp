// The tube's language: polylines whose corners each have their own radius, and their refusals.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

// A polyline of right-angle corners: (0, 0) -> (20, 0) -> (20, 16) -> (4, 16), corner_radius as given.
std::string zigzag(const std::string& corner_radius) {
  return "tube:\n"
         "  curve:\n"
         "    - polyline: {points: [[0, 0], [20, 0], [20, 16], [4, 16]], corner_radius: " + corner_radius + "}\n"
         "  radius: 1\n"
         "robots:\n"
         "  placement:\n"
         "    - positions: [[3, 0]]\n";
}

// Each right-angle corner of radius r cuts r off both its segments and puts back a quarter circle,
// (pi / 2) r: the length falls by (2 - pi / 2) r a corner.
double zigzag_length(double r1, double r2) {
  const double straight = 20 + 16 + 16, corner = 2.0 - std::numbers::pi / 2.0;
  return straight - corner * (r1 + r2);
}

TEST(TubeReader, APolylineTakesOneRadiusPerInteriorCorner) {
  const Scene s = test::scene_from(zigzag("[4, 2]"));
  EXPECT_NEAR(s.tube.length(), zigzag_length(4, 2), 1e-6);
  // Halfway round the first corner the curve is 4 m from its centre (16, 4); round the second, 2 m from (18, 14).
  const double first = (20 - 4) + 0.25 * std::numbers::pi * 4;
  EXPECT_NEAR((s.tube.frame(first).point - Vec2(16, 4)).norm(), 4.0, 1e-6);
  const double second = (20 - 4) + 0.5 * std::numbers::pi * 4 + (16 - 4 - 2) + 0.25 * std::numbers::pi * 2;
  EXPECT_NEAR((s.tube.frame(second).point - Vec2(18, 14)).norm(), 2.0, 1e-6);
  EXPECT_NEAR(s.tube.frame(s.tube.length()).point.x(), 4.0, 1e-6);
}

TEST(TubeReader, ANumberStillRoundsEveryCornerAlike) {
  EXPECT_NEAR(test::scene_from(zigzag("3")).tube.length(), zigzag_length(3, 3), 1e-6);
  EXPECT_NEAR(test::scene_from(zigzag("3")).tube.length(), test::scene_from(zigzag("[3, 3]")).tube.length(), 1e-12);
}

// Each refusal is located at the value at fault: line 3 of the scene, the column of the list or its entry.
TEST(TubeReader, AListOfTheWrongLengthIsRefusedWithTheCountExpected) {
  const std::string e = test::scene_refusal(zigzag("[4, 2, 1]"));
  EXPECT_EQ(e.rfind("inline.yaml:3:", 0), 0u) << e;
  EXPECT_NE(e.find("corner_radius"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 2 radii [m], one for each interior point of the 4 points"), std::string::npos) << e;
  EXPECT_NE(e.find("got 3"), std::string::npos) << e;
}

TEST(TubeReader, ANegativeRadiusIsRefusedAtItsEntry) {
  const std::string list = "[4, -2]";
  const std::string e = test::scene_refusal(zigzag(list));
  const size_t column = std::string("    - polyline: {points: [[0, 0], [20, 0], [20, 16], [4, 16]], corner_radius: [4, ").size() + 1;
  EXPECT_EQ(e.rfind("inline.yaml:3:" + std::to_string(column) + ":", 0), 0u) << e;
  EXPECT_NE(e.find("corner_radius[1]"), std::string::npos) << e;
}

TEST(TubeReader, ARadiusTooLargeForItsSegmentIsRefusedAtThatRadius) {
  // The middle segment is 16 m: radii 10 and 8 cut 18 m of it.
  const std::string e = test::scene_refusal(zigzag("[10, 8]"));
  const size_t column = std::string("    - polyline: {points: [[0, 0], [20, 0], [20, 16], [4, 16]], corner_radius: [").size() + 1;
  EXPECT_EQ(e.rfind("inline.yaml:3:" + std::to_string(column) + ":", 0), 0u) << e;
  EXPECT_NE(e.find("corner_radius[0]: radius 10 m is too large for the segment from (20, 0) to (20, 16)"), std::string::npos) << e;
  EXPECT_EQ(test::scene_refusal(zigzag("[10, 6]")), "") << "10 + 6 = 16 m fit exactly";
}

TEST(TubeReader, AZeroRadiusWhereThePolylineTurnsIsRefusedAtItsEntry) {
  const std::string e = test::scene_refusal(zigzag("[4, 0]"));
  EXPECT_NE(e.find("corner_radius[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("turns by 90 degrees"), std::string::npos) << e;
}

}  // namespace
}  // namespace tubeswarm
