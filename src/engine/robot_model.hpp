// The robot model, between the controller and the body (robots.model): the controller says what it wants
// of a robot, a velocity of its controlled point in the plane (RobotCommand: v_i, or w_i under the
// baseline, model.md section 4); the model says what the body does with it (BodyMotion), which physics.cpp
// gives to Box2D. docs/scene-format.md describes the models and their fields.
#pragma once

#include <array>

#include "base/geometry.hpp"
#include "engine/physics.hpp"
#include "engine/scene.hpp"

namespace tubeswarm {

struct RobotCommand {
  Vec2 velocity = Vec2::Zero();  // [m/s] of the robot's controlled point
};

// What the model knows of the body: its heading and the velocity it was given last step.
struct BodyState {
  double heading = 0.0;           // [rad]
  Vec2 velocity = Vec2::Zero();   // [m/s] of the centre
};

// The point the controller steers: the unicycle's point `lookahead` ahead of its centre along its heading
// (the near-identity diffeomorphism of the Robotarium's si-to-uni mapping), the centre itself otherwise.
Vec2 controlled_point(const RobotParams& robots, const Vec2& centre, double heading);

// Differential drive: wheel speeds from the centre's speed v and turn rate omega, and back.
struct Wheels {
  double left = 0.0, right = 0.0;  // [rad/s]
};
Wheels wheel_speeds(const RobotParams& robots, double v, double omega);
void unicycle_velocity(const RobotParams& robots, const Wheels& wheels, double& v, double& omega);
// Wheels within max_wheel_speed: both scaled by one factor (the turn ratio kept) or each clipped.
Wheels saturate_wheels(const RobotParams& robots, const Wheels& wheels);

// What the body does during a step of dt under `command`:
//   single_integrator: its centre moves at the command, without turning;
//   unicycle: v = cos(theta) u_x + sin(theta) u_y, omega = (-sin(theta) u_x + cos(theta) u_y) / lookahead,
//             |omega| <= max_turn_rate, |v| <= max_speed, then the wheels saturated; the centre moves along
//             its heading at v and turns at omega, so the controlled point moves at u while no limit acts;
//   double_integrator: the velocity moves towards the command by at most max_acceleration dt.
// `wheels_limited`, if given, says whether the unicycle's wheels had to be saturated.
BodyMotion body_motion(const RobotParams& robots, const RobotCommand& command, const BodyState& body, double dt,
                       bool* wheels_limited = nullptr);

// Each model's motion, a file each in robot_models/.
using MotionFunction = BodyMotion (*)(const RobotParams& robots, const RobotCommand& command, const BodyState& body,
                                      double dt, bool* limited);
BodyMotion single_integrator_motion(const RobotParams&, const RobotCommand&, const BodyState&, double, bool*);
BodyMotion unicycle_motion(const RobotParams&, const RobotCommand&, const BodyState&, double, bool*);
BodyMotion double_integrator_motion(const RobotParams&, const RobotCommand&, const BodyState&, double, bool*);

// The robot models, a row each: what the loader, the physics, the step, the safety filter and the renderer
// ask of a model, so that none of them names one. Adding a model is its motion (a file in robot_models/),
// its row here, and its parameters (RobotParams; read in load/scene_loader.cpp, shown in run/output.cpp's
// summary): docs/architecture.md.
struct RobotModelSpec {
  RobotModel model;
  const char* name;                     // robots.model in a scene
  std::array<const char*, 7> fields;    // its own fields under robots (nullptr after the last): refused under another
  bool turns;     // it has a heading: its Box2D body rotates, starts along the curve's tangent, is drawn with a tick,
                  // and the controller steers its point `lookahead` ahead (max_turn_rate bounds a step's turn)
  bool inertial;  // it keeps its velocity from step to step: the filter's reach is max_acceleration dt around it
  MotionFunction motion;
};
inline constexpr RobotModelSpec kRobotModels[] = {
    {RobotModel::SingleIntegrator, "single_integrator", {}, false, false, single_integrator_motion},
    {RobotModel::Unicycle, "unicycle",
     {"lookahead", "wheel_radius", "axle_length", "max_wheel_speed", "max_speed", "max_turn_rate", "wheel_saturation"},
     true, false, unicycle_motion},
    {RobotModel::DoubleIntegrator, "double_integrator", {"max_acceleration"}, false, true, double_integrator_motion},
};
const RobotModelSpec& model_spec(RobotModel model);
const char* to_string(RobotModel model);  // its name

}  // namespace tubeswarm
