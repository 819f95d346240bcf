#include "robot_model.hpp"

#include <algorithm>
#include <cmath>

#include "scene.hpp"

namespace tubeswarm {

Vec2 controlled_point(const RobotParams& robots, const Vec2& centre, double heading) {
  if (robots.model != RobotModel::Unicycle) return centre;
  return centre + robots.lookahead * Vec2(std::cos(heading), std::sin(heading));
}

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

BodyMotion body_motion(const RobotParams& r, const RobotCommand& command, const BodyState& body, double dt,
                       bool* wheels_limited) {
  if (wheels_limited) *wheels_limited = false;
  switch (r.model) {
    case RobotModel::SingleIntegrator:
      return {command.velocity, 0.0};
    case RobotModel::Unicycle: {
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
    case RobotModel::DoubleIntegrator: {
      Vec2 change = command.velocity - body.velocity;
      const double most = r.max_acceleration * dt, n = change.norm();
      if (n > most) change *= most / n;
      return {body.velocity + change, 0.0};
    }
  }
  return {command.velocity, 0.0};
}

}  // namespace tubeswarm
