#include "robot_model.hpp"

#include "scene.hpp"

namespace tubeswarm {

BodyMotion body_motion(const RobotParams&, const RobotCommand& command) { return {command.velocity, 0.0}; }

}  // namespace tubeswarm
