// The Robotarium's own checks (../shared/docs/robotarium.md), counted as their own figures so that a run
// tells whether the testbed would have flagged it: collisions of the points check_ahead in front of the
// centres closer than check_distance, centres outside the arena, and wheel speeds over the limit.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

namespace tubeswarm {

struct ArenaParams;

struct RobotariumFlags {
  long collisions = 0;      // pair-steps with the two checked points closer than check_distance
  long collision_steps = 0; // steps with at least one such pair
  long outside = 0;         // robot-steps with the centre outside the arena
  double closest = std::numeric_limits<double>::infinity();  // [m] the checked points' smallest distance
};

// One step's checks on the `robots` given (those in the tube), from their body centres and headings; the
// wheels are counted where the robot model saturates them (State::wheels_limited).
void check_robotarium(const ArenaParams& arena, const Eigen::Matrix2Xd& centre, const std::vector<double>& heading,
                      const std::vector<int>& robots, RobotariumFlags& flags);

}  // namespace tubeswarm
