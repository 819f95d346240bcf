#include "tube/walls.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

TEST(Walls, DistanceInAStraightTubeIsTheGapToTheNearerWall) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {20, 0})}, false), WidthProfile::constant(2.0), WidthProfile::constant(3.0));
  const Walls w(t);
  EXPECT_NEAR(w.distance(Vec2(5, 0)), 2.0, 1e-12);
  EXPECT_NEAR(w.distance(Vec2(5, -2.5)), 0.5, 1e-12);
  EXPECT_NEAR(w.distance(Vec2(5, 1.9)), 0.1, 1e-12);
  EXPECT_NEAR(w.distance(Vec2(5, 1.9), 0.05), 0.05, 0.0);  // the limit caps the search
}

TEST(Walls, TerminalCrossSectionsAreNotWalls) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {20, 0})}, false), WidthProfile::constant(2.0), WidthProfile::constant(2.0));
  EXPECT_NEAR(Walls(t).distance(Vec2(19.9, 0)), 2.0, 1e-12);
}

TEST(Walls, DistanceInABendIsEuclidean) {
  const Tube t(Curve({CurvePiece::arc({0, 0}, 10.0, -M_PI / 2, M_PI)}, false), WidthProfile::constant(2.0),
               WidthProfile::constant(2.0));
  const Walls w(t);
  EXPECT_NEAR(w.distance(Vec2(10.5, 0.0)), 1.5, 2e-4);  // outer wall radius 12, polyline within 1e-4
  EXPECT_NEAR(w.distance(Vec2(8.3, 0.0)), 0.3, 2e-4);   // inner wall radius 8
}

TEST(Walls, NearestFindsEachSidesClosestPointAndItsEdgeFromTheEntrance) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {20, 0})}, false), WidthProfile::constant(2.0), WidthProfile::constant(3.0));
  const Walls w(t);
  const Walls::Nearest up = w.nearest(Vec2(5.3, 1.5), Walls::Side::Upper, 1.0);
  EXPECT_NEAR(up.distance, 0.5, 1e-12);
  EXPECT_NEAR((up.point - Vec2(5.3, 2.0)).norm(), 0.0, 1e-12);
  const Walls::Nearest down = w.nearest(Vec2(5.3, -2.5), Walls::Side::Lower, 1.0);
  EXPECT_NEAR(down.distance, 0.5, 1e-12);
  // Edge indices count from C(0) on both walls: the edge under x = 5.3 is the same on each.
  EXPECT_EQ(up.segment, test::edge_under(w.upper(), 5.3));
  EXPECT_EQ(down.segment, test::edge_under(w.lower(), 5.3));
  EXPECT_TRUE(std::isinf(w.nearest(Vec2(5.3, 0.0), Walls::Side::Upper, 1.0).distance));  // 2 m away: beyond the limit
}

TEST(Walls, PolylinesRunAlongIncreasingL) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {20, 0})}, false), WidthProfile::constant(2.0), WidthProfile::constant(2.0));
  const Walls w(t);
  EXPECT_LT(w.upper().front().x(), w.upper().back().x());
  EXPECT_NEAR(w.upper().front().y(), 2.0, 1e-12);
  EXPECT_NEAR(w.lower().back().y(), -2.0, 1e-12);
}

}  // namespace
}  // namespace tubeswarm
