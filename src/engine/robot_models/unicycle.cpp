// The unicycle, a differential drive (the Robotarium's GRITSBot, ../shared/docs/robotarium.md): the command
// steers the point `lookahead` ahead of its centre (the near-identity diffeomorphism), within max_speed,
// max_turn_rate and the wheels' max_wheel_speed.
#include <algorithm>
#include <cmath>

#include "engine/robot_model.hpp"
#include "engine/scene.hpp"

namespace tubeswarm {

Wheels wheel_speeds(const RobotParams& r, double v, double omega) {
  return {(2.0 * v - r.axle_length * omega) / (2.0 * r.wheel_radius),
          (2.0 * v + r.axle_length * omega) / (2.0 * r.wheel_radius)};
}

void unicycle_velocity(const RobotParams& r, const Wheels& w, double& v, double& omega) {
  v = r.wheel_radius * (w.left + w.right) / 2.0;
  omega = r.wheel_radius * (w.right - w.left) / r.axle_length;
}

Wheels saturate_wheels(const RobotParams& r, const Wheels& w) {
  const double limit = r.max_wheel_speed;
  if (r.wheel_saturation == WheelSaturation::Clip)
    return {std::clamp(w.left, -limit, limit), std::clamp(w.right, -limit, limit)};
  const double fastest = std::max(std::abs(w.left), std::abs(w.right));
  if (fastest <= limit) return w;
  const double scale = limit / fastest;
  return {w.left * scale, w.right * scale};
}

// v = cos(theta) u_x + sin(theta) u_y, omega = (-sin(theta) u_x + cos(theta) u_y) / lookahead, each within its
// limit, then the wheels saturated.
BodyMotion unicycle_motion(const RobotParams& r, const RobotCommand& command, const BodyState& body, double,
                           bool* wheels_limited) {
  const double c = std::cos(body.heading), s = std::sin(body.heading);
  const Vec2& u = command.velocity;
  double v = std::clamp(c * u.x() + s * u.y(), -r.max_speed, r.max_speed);
  double omega = std::clamp((-s * u.x() + c * u.y()) / r.lookahead, -r.max_turn_rate, r.max_turn_rate);
  const Wheels wanted = wheel_speeds(r, v, omega);
  const Wheels wheels = saturate_wheels(r, wanted);
  if (wheels.left != wanted.left || wheels.right != wanted.right) {
    if (wheels_limited) *wheels_limited = true;
    unicycle_velocity(r, wheels, v, omega);
  }
  return {v * Vec2(c, s), omega};
}

}  // namespace tubeswarm
