#include "base/neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace tubeswarm {
namespace {

TEST(NeighborGrid, AgreesWithBruteForceOnPairsAndNearestNeighbours) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 30.0);
  Eigen::Matrix2Xd pos(2, 300);
  for (int i = 0; i < 300; ++i) pos.col(i) = Vec2(u(rng), u(rng) / 3.0);
  std::vector<int> robots;
  for (int i = 0; i < 300; i += 2) robots.push_back(i);  // every other robot is indexed
  NeighborGrid grid;
  grid.build(pos, robots, 1.2);
  for (int i : robots) {
    std::vector<int> found;
    grid.for_each_within(i, 1.2, [&](int j, double) { found.push_back(j); });
    std::sort(found.begin(), found.end());
    std::vector<int> expected;
    double nearest = INFINITY;
    for (int j : robots) {
      if (j == i) continue;
      const double d = (pos.col(i) - pos.col(j)).norm();
      nearest = std::min(nearest, d);
      if (d <= 1.2) expected.push_back(j);
    }
    EXPECT_EQ(found, expected);
    EXPECT_DOUBLE_EQ(grid.nearest_distance(i), nearest);
  }
}

// nearest_distance keeps squared distances and takes one square root: the bits of the least |p_i - p_j|,
// by the scan of a few robots and by the ring search of many.
TEST(NeighborGrid, NearestDistanceIsTheLeastNormBitForBit) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int n : {2, 25, 64, 65, 400}) {
    Eigen::Matrix2Xd pos(2, n);
    for (int i = 0; i < n; ++i) pos.col(i) = Vec2(u(rng), u(rng) / 4.0);
    std::vector<int> robots(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) robots[static_cast<size_t>(i)] = i;
    NeighborGrid grid;
    grid.build(pos, robots, 1.2);
    for (int i : robots) {
      double nearest = INFINITY;
      for (int j : robots)
        if (j != i) nearest = std::min(nearest, (pos.col(i) - pos.col(j)).norm());
      EXPECT_EQ(grid.nearest_distance(i), nearest) << n << " robots, robot " << i;
    }
  }
}

TEST(NeighborGrid, ALoneRobotHasNoNeighbour) {
  Eigen::Matrix2Xd pos(2, 1);
  pos << 1.0, 2.0;
  NeighborGrid grid;
  grid.build(pos, {0}, 1.0);
  EXPECT_EQ(grid.nearest_distance(0), INFINITY);
}

}  // namespace
}  // namespace tubeswarm
