#include "swarm.hpp"

#include <gtest/gtest.h>

namespace tubeswarm {
namespace {

TEST(Swarm, GridFillsColumnsAlongXAndRowsAlongY) {
  GridBlock g;
  g.origin = Vec2(2.0, -2.0);
  g.rows = 2;
  g.columns = 3;
  g.spacing = Vec2(1.5, 1.2);
  const std::vector<Vec2> p = grid_positions(g);
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p[0], Vec2(2.0, -2.0));
  EXPECT_EQ(p[1], Vec2(2.0, -0.8));
  EXPECT_EQ(p[5], Vec2(5.0, -0.8));
}

TEST(Swarm, FirstOverlapFindsTheClosePair) {
  EXPECT_FALSE(first_overlap({{0, 0}, {1.1, 0}, {0, 1.1}}, 1.0));
  const auto pair = first_overlap({{0, 0}, {5, 0}, {5.9, 0.1}, {9, 9}}, 1.0);
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->first, 1);
  EXPECT_EQ(pair->second, 2);
}

TEST(Swarm, RandomPlacementKeepsDiscsApartInsideAndAwayFromExistingRobots) {
  const Tube t(Curve({CurvePiece::arc({0, 0}, 10.0, -M_PI / 2, M_PI)}, false), WidthProfile::constant(2.0),
               WidthProfile::constant(2.0));
  const Walls w(t);
  RandomBlock r;
  r.count = 50;
  r.l_from = 0.0;
  r.l_to = t.length();
  r.seed = 3;
  const std::vector<Vec2> existing{{10.0, 0.0}};
  const std::vector<Vec2> p = random_positions(t, w, r, 0.5, existing);
  ASSERT_EQ(p.size(), 50u);
  std::vector<Vec2> all(p);
  all.push_back(existing[0]);
  EXPECT_FALSE(first_overlap(all, 1.0));
  for (const Vec2& x : p) EXPECT_GT(w.distance(x), 0.5);
  EXPECT_EQ(p, random_positions(t, w, r, 0.5, existing));
}

TEST(Swarm, RandomPlacementReturnsFewerWhenTheyCannotFit) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {5, 0})}, false), WidthProfile::constant(1.0), WidthProfile::constant(1.0));
  RandomBlock r;
  r.count = 100;
  r.l_to = 5.0;
  EXPECT_LT(random_positions(t, Walls(t), r, 0.5, {}).size(), 100u);
}

}  // namespace
}  // namespace tubeswarm
