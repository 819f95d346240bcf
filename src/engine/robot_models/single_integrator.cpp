// The single integrator (the paper's robot, model.md section 4): its centre moves at the command, without
// turning.
#include "engine/robot_model.hpp"

namespace tubeswarm {

BodyMotion single_integrator_motion(const RobotParams&, const RobotCommand& command, const BodyState&, double, bool*) {
  return {command.velocity, 0.0};
}

}  // namespace tubeswarm
