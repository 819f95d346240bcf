// The double integrator: the body's velocity moves towards the command by at most max_acceleration dt a step.
#include "engine/robot_model.hpp"
#include "engine/scene.hpp"

namespace tubeswarm {

BodyMotion double_integrator_motion(const RobotParams& r, const RobotCommand& command, const BodyState& body, double dt,
                                    bool*) {
  Vec2 change = command.velocity - body.velocity;
  const double most = r.max_acceleration * dt, n = change.norm();
  if (n > most) change *= most / n;
  return {body.velocity + change, 0.0};
}

}  // namespace tubeswarm
