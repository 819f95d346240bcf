// The robot model, between the controller and the body (robots.model): the controller says what it wants
// of a robot, a velocity in the plane (RobotCommand: v_i, or w_i under the baseline, model.md section 4);
// the model says what the body does with it (BodyMotion), which physics.cpp gives to Box2D.
#pragma once

#include "geometry.hpp"
#include "physics.hpp"

namespace tubeswarm {

struct RobotParams;

struct RobotCommand {
  Vec2 velocity = Vec2::Zero();  // [m/s] of the robot's controlled point
};

// single_integrator: a holonomic disc, whose centre moves at the commanded velocity and never turns.
BodyMotion body_motion(const RobotParams& robots, const RobotCommand& command);

}  // namespace tubeswarm
