#include "engine/robotarium.hpp"

#include <algorithm>
#include <cmath>

#include "engine/scene.hpp"

namespace tubeswarm {

void check_robotarium(const ArenaParams& a, const Eigen::Matrix2Xd& centre, const std::vector<double>& heading,
                      const std::vector<int>& robots, RobotariumFlags& f) {
  auto checked = [&](int i) -> Vec2 {
    return Vec2(centre.col(i)) + a.check_ahead * Vec2(std::cos(heading[i]), std::sin(heading[i]));
  };
  bool collided = false;
  // All pairs: the Robotarium holds at most 50 robots (the loader refuses more with these checks).
  for (size_t x = 0; x < robots.size(); ++x) {
    const int i = robots[x];
    const Vec2 p = checked(i);
    const Vec2 c = centre.col(i);
    if ((c.array() < a.lo.array()).any() || (c.array() > a.hi.array()).any()) ++f.outside;
    for (size_t y = x + 1; y < robots.size(); ++y) {
      const double d = (p - checked(robots[y])).norm();
      f.closest = std::min(f.closest, d);
      if (d < a.check_distance) {
        ++f.collisions;
        collided = true;
      }
    }
  }
  f.collision_steps += collided;
}

}  // namespace tubeswarm
