// The robot models (robots.model): what a body does with the controller's command.
#include "engine/robot_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "load/scene_error.hpp"
#include "load/scene_loader.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

RobotParams unicycle() {
  RobotParams r;
  r.model = RobotModel::Unicycle;
  return r;  // the GRITSbot's figures
}

TEST(Unicycle, CannotMoveSideways) {
  const RobotParams r = unicycle();
  for (double heading : {0.0, 0.7, -2.4}) {
    const Vec2 ahead(std::cos(heading), std::sin(heading)), side(-ahead.y(), ahead.x());
    // A command straight to the side turns the robot and does not move its centre at all; any command
    // moves the centre along its heading only.
    const BodyMotion sideways = body_motion(r, {0.05 * side}, {heading, Vec2::Zero()}, 0.033);
    EXPECT_NEAR(sideways.velocity.norm(), 0.0, 1e-15);
    EXPECT_GT(sideways.turn_rate, 0.0);
    const BodyMotion any = body_motion(r, {Vec2(0.03, -0.08)}, {heading, Vec2::Zero()}, 0.033);
    EXPECT_NEAR(any.velocity.dot(side), 0.0, 1e-15);
  }
}

TEST(Unicycle, ItsControlledPointMovesAtTheCommandWhileNoLimitActs) {
  const RobotParams r = unicycle();
  const double heading = 0.4, dt = 1e-4;
  const Vec2 centre(0.3, -0.2), u(0.06, 0.02);
  const BodyMotion m = body_motion(r, {u}, {heading, Vec2::Zero()}, dt);
  const Vec2 before = controlled_point(r, centre, heading);
  const Vec2 after = controlled_point(r, centre + dt * m.velocity, heading + dt * m.turn_rate);
  EXPECT_NEAR(((after - before) / dt - u).norm(), 0.0, 1e-5);  // first order in dt
  EXPECT_NEAR((before - centre).norm(), r.lookahead, 1e-15);
}

TEST(Unicycle, ScalingTheWheelsKeepsTheTurnRatioAndClippingDoesNot) {
  RobotParams r = unicycle();
  r.max_speed = 10.0;  // only the wheels limit here
  r.max_turn_rate = 100.0;
  const RobotCommand fast{Vec2(0.5, 0.3)};  // far beyond 12.5 rad/s per wheel
  const double heading = 0.0;
  const double v_wanted = fast.velocity.x(), omega_wanted = fast.velocity.y() / r.lookahead;
  bool limited = false;
  const BodyMotion scaled = body_motion(r, fast, {heading, Vec2::Zero()}, 0.033, &limited);
  EXPECT_TRUE(limited);
  EXPECT_NEAR(scaled.velocity.x() / scaled.turn_rate, v_wanted / omega_wanted, 1e-12);
  const Wheels w = wheel_speeds(r, scaled.velocity.x(), scaled.turn_rate);
  EXPECT_NEAR(std::max(std::abs(w.left), std::abs(w.right)), r.max_wheel_speed, 1e-9);
  r.wheel_saturation = WheelSaturation::Clip;
  const BodyMotion clipped = body_motion(r, fast, {heading, Vec2::Zero()}, 0.033);
  EXPECT_GT(std::abs(clipped.velocity.x() / clipped.turn_rate - v_wanted / omega_wanted), 1e-3);
  const Wheels c = wheel_speeds(r, clipped.velocity.x(), clipped.turn_rate);
  EXPECT_LE(std::max(std::abs(c.left), std::abs(c.right)), r.max_wheel_speed + 1e-9);
}

// The speed and turn limits by themselves (wheels far from theirs): the GRITSbot's 0.2 m/s and 3.64 rad/s,
// forwards, backwards and both turns, while a command within them passes as it is.
TEST(Unicycle, ItsSpeedAndTurnRateStopAtTheirLimits) {
  RobotParams r = unicycle();
  r.max_wheel_speed = 1e6;  // only max_speed and max_turn_rate limit here
  const BodyState ahead{0.0, Vec2::Zero()};
  for (double sign : {1.0, -1.0}) {
    bool limited = false;
    // Along the heading at 1 m/s: the centre goes at 0.2 m/s and does not turn.
    const BodyMotion fast = body_motion(r, {Vec2(sign * 1.0, 0.0)}, ahead, 0.033, &limited);
    EXPECT_DOUBLE_EQ(fast.velocity.x(), sign * r.max_speed);
    EXPECT_EQ(fast.velocity.y(), 0.0);
    EXPECT_EQ(fast.turn_rate, 0.0);
    EXPECT_FALSE(limited) << "no wheel limit acts";
    // Sideways at 1 m/s: omega = u_y / d = 20 rad/s wanted, 3.64 given, and the centre does not move.
    const BodyMotion turn = body_motion(r, {Vec2(0.0, sign * 1.0)}, ahead, 0.033);
    EXPECT_DOUBLE_EQ(turn.turn_rate, sign * r.max_turn_rate);
    EXPECT_EQ(turn.velocity.norm(), 0.0);
  }
  // Within both: v = 0.15 m/s and omega = 0.1 / 0.05 = 2 rad/s, as commanded.
  const BodyMotion within = body_motion(r, {Vec2(0.15, 0.1)}, ahead, 0.033);
  EXPECT_DOUBLE_EQ(within.velocity.x(), 0.15);
  EXPECT_DOUBLE_EQ(within.turn_rate, 2.0);
}

TEST(Unicycle, WheelsAndBodyVelocityConvertBothWays) {
  const RobotParams r = unicycle();
  const Wheels w = wheel_speeds(r, 0.1, 1.5);
  double v = 0.0, omega = 0.0;
  unicycle_velocity(r, w, v, omega);
  EXPECT_NEAR(v, 0.1, 1e-15);
  EXPECT_NEAR(omega, 1.5, 1e-14);
  EXPECT_NEAR(w.right - w.left, r.axle_length * 1.5 / r.wheel_radius, 1e-12);
}

TEST(DoubleIntegrator, TracksTheCommandWithBoundedAcceleration) {
  RobotParams r;
  r.model = RobotModel::DoubleIntegrator;
  r.max_acceleration = 2.0;
  const double dt = 0.01;
  BodyState body;
  const RobotCommand command{Vec2(1.0, 0.5)};
  int steps = 0;
  while ((body.velocity - command.velocity).norm() > 1e-12 && steps < 1000) {
    const BodyMotion m = body_motion(r, command, body, dt);
    EXPECT_LE((m.velocity - body.velocity).norm(), r.max_acceleration * dt * (1 + 1e-12));
    body.velocity = m.velocity;
    ++steps;
  }
  EXPECT_EQ(steps, static_cast<int>(std::ceil(command.velocity.norm() / (r.max_acceleration * dt))));
}

TEST(SingleIntegrator, TheBodyMovesAtTheCommand) {
  const RobotParams r;
  const BodyMotion m = body_motion(r, {Vec2(1.5, -0.25)}, {1.0, Vec2(9.0, 9.0)}, 0.01);
  EXPECT_EQ(m.velocity, Vec2(1.5, -0.25));
  EXPECT_EQ(m.turn_rate, 0.0);
}

// In Box2D: a unicycle's body turns as it follows the ring, its heading is in the state, and the controlled
// point lies `lookahead` ahead of its centre.
TEST(Unicycle, BodiesTurnInBoxTwoDAndTheStateCarriesTheirHeadings) {
  const Scene s = load_scene(test::source_path("scenes/robotarium_annular.yaml"), {"simulation.duration=20"});
  State st = initial_state(s);
  const double start = st.heading[0];
  // Along the tangent at the centre's cross-section; st.frame is the controlled point's, 0.05 m further round.
  EXPECT_NEAR(start, std::atan2(st.frame[0].tangent.y(), st.frame[0].tangent.x()), 0.2) << "along the curve";
  EXPECT_NEAR((st.pos.col(0) - st.centre.col(0)).norm(), s.robots.lookahead, 1e-12);
  run(s, st);
  EXPECT_GT(std::abs(st.heading[0] - start), 0.3) << "the robot turned with the ring";
  EXPECT_NEAR((st.pos.col(0) - controlled_point(s.robots, st.centre.col(0), st.heading[0])).norm(), 0.0, 1e-15);
  const double tangent = std::atan2(st.frame[0].tangent.y(), st.frame[0].tangent.x());
  EXPECT_LT(std::abs(std::remainder(st.heading[0] - tangent, 2 * M_PI)), 0.5) << "and heads along it";
}

TEST(RobotModelFields, AreRefusedUnderAnotherModelAndCheckedUnderTheirOwn) {
  const std::string base = test::straight_tube_yaml(10, 2, "    - positions: [[2, 0]]\n");
  auto with = [&](const std::string& fields) {
    std::string y = base;
    y.replace(y.find("robots:\n"), 8, "robots:\n" + fields);
    return y;
  };
  EXPECT_EQ(test::scene_refusal(with("  model: unicycle\n")), "");
  EXPECT_NE(test::scene_refusal(with("  lookahead: 0.1\n")).find("'lookahead' is a field of model: unicycle; this scene's model is "
                                                     "single_integrator"),
            std::string::npos);
  EXPECT_NE(test::scene_refusal(with("  model: unicycle\n  max_acceleration: 2\n")).find("field of model: double_integrator"),
            std::string::npos);
  EXPECT_NE(test::scene_refusal(with("  model: bicycle\n")).find("bicycle"), std::string::npos);
  EXPECT_NE(test::scene_refusal(with("  model: unicycle\n  wheel_saturation: squash\n")).find("squash"), std::string::npos);
  EXPECT_NE(test::scene_refusal(with("  model: unicycle\n  lookahead: 2\n")).find("expected a lookahead below"), std::string::npos);
  EXPECT_NE(test::scene_refusal(with("  body_radius: -1\n")).find("body_radius"), std::string::npos);
}

}  // namespace
}  // namespace tubeswarm
