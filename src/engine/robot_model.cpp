#include "engine/robot_model.hpp"

#include <cmath>

#include "engine/scene.hpp"

namespace tubeswarm {

const RobotModelSpec& model_spec(RobotModel model) {
  for (const RobotModelSpec& m : kRobotModels)
    if (m.model == model) return m;
  return kRobotModels[0];
}

const char* to_string(RobotModel model) { return model_spec(model).name; }

Vec2 controlled_point(const RobotParams& robots, const Vec2& centre, double heading) {
  if (!model_spec(robots.model).turns) return centre;
  return centre + robots.lookahead * Vec2(std::cos(heading), std::sin(heading));
}

BodyMotion body_motion(const RobotParams& r, const RobotCommand& command, const BodyState& body, double dt,
                       bool* wheels_limited) {
  if (wheels_limited) *wheels_limited = false;
  return model_spec(r.model).motion(r, command, body, dt, wheels_limited);
}

}  // namespace tubeswarm
