#include "engine/swarm.hpp"

#include <algorithm>
#include <cmath>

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

TEST(Swarm, JitterIsSeededBoundedAndTheSameForTheSameSeed) {
  const std::vector<Vec2> grid = grid_positions({Vec2(0, 0), 4, 5, Vec2(1.5, 1.5)});
  std::vector<Vec2> a = grid, b = grid, c = grid;
  jitter_positions(a, 0.1, 7);
  jitter_positions(b, 0.1, 7);
  jitter_positions(c, 0.1, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double largest = 0.0, mean_x = 0.0;
  for (size_t k = 0; k < grid.size(); ++k) {
    largest = std::max(largest, (a[k] - grid[k]).norm());
    mean_x += (a[k] - grid[k]).x() / static_cast<double>(grid.size());
  }
  EXPECT_LE(largest, 0.1);
  EXPECT_GT(largest, 0.05);  // 20 draws in the disc: one beyond half the radius, but for 1 in 10^12
  EXPECT_LT(std::abs(mean_x), 0.05);
}

TEST(Swarm, JitterIsPinnedAcrossCompilersAndPlatforms) {
  // mt19937_64 is specified to the bit and the doubles are made by hand, one draw per statement: g++ and
  // clang (the sanitizer build) must agree to the last bit. A change here changes every jittered scene.
  std::vector<Vec2> p(2, Vec2::Zero());
  jitter_positions(p, 0.1, 7);
  EXPECT_EQ(p[0].x(), -0.048568386247200612);
  EXPECT_EQ(p[0].y(), 0.04358113692980068);
  EXPECT_EQ(p[1].x(), 0.05114900694801934);
  EXPECT_EQ(p[1].y(), 0.019237756155686639);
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
