#include "controller.hpp"

#include <gtest/gtest.h>

namespace tubeswarm {
namespace {

TEST(Saturate, KeepsSlowCommandsAndClipsFastOnesToTheLimitInTheSameDirection) {
  EXPECT_EQ(saturate(Vec2(1.0, 2.0), 3.0), Vec2(1.0, 2.0));
  const Vec2 v = saturate(Vec2(3.0, 4.0), 3.0);
  EXPECT_NEAR(v.norm(), 3.0, 1e-15);
  EXPECT_NEAR(v.x() / v.y(), 0.75, 1e-15);
}

TEST(DensityScale, ExactMeetsConditionOneWithEquality) {
  EXPECT_EQ(u_density_scale(U4Scaling::Exact, 2.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(u_density_scale(U4Scaling::Exact, 1.0, 3.0), 1.0 / 3.0);
}

TEST(DensityScale, StepsTakeTheFirstFivePercentStepThatFits) {
  EXPECT_EQ(u_density_scale(U4Scaling::Steps, 2.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(u_density_scale(U4Scaling::Steps, 1.0, 3.0), 0.30);  // 0.35 * 3 > 1 >= 0.30 * 3
  EXPECT_DOUBLE_EQ(u_density_scale(U4Scaling::Steps, 1.0, 1.01), 0.95);
  EXPECT_EQ(u_density_scale(U4Scaling::Steps, 0.0, 1.0), 0.0);
}

TEST(DensityTerm, PointsDownTheDensityExcessAndNeverOutgrowsSafeNavigation) {
  ControllerParams c;
  const Vec2 u123(2.0, 0.0);
  const Vec2 u4 = u_density(c, 0.05, Vec2(0.0, 0.01), Vec2::Zero(), u123);
  EXPECT_LT(u4.y(), 0.0);  // denser above: move down
  EXPECT_NEAR(u4.x(), 0.0, 1e-15);
  EXPECT_NEAR(u4.norm(), 0.8, 1e-12);  // alpha |grad| / rho = 4 * 0.01 / 0.05, under |u123|
  const Vec2 big = u_density(c, 0.001, Vec2(0.0, 0.01), Vec2::Zero(), u123);
  EXPECT_NEAR(big.norm(), 2.0, 1e-12);
}

TEST(KeepTerm, PushesBackFromTheNearWallOnly) {
  ControllerParams c;
  RobotParams r;
  const Tube t(Curve({CurvePiece::line({0, 0}, {10, 0})}, false), WidthProfile::constant(2.0), WidthProfile::constant(2.0));
  const CurveFrame f = t.frame(5.0);
  EXPECT_LT(u_keep(c, r, t, f, {5.0, 1.4}).y(), 0.0);   // d_t = 0.6 < r_a: away from the upper wall
  EXPECT_GT(u_keep(c, r, t, f, {5.0, -1.4}).y(), 0.0);  // and from the lower one
  EXPECT_EQ(u_keep(c, r, t, f, {5.0, 0.5}).norm(), 0.0);  // d_t = 1.5 > r_a: no effect
}

TEST(AvoidTerm, PushesARobotAwayFromAClosePairOnly) {
  ControllerParams c;
  RobotParams r;
  const Vec2 push = u_avoid_pair(c, r, Vec2(1.1, 0.0), 1.1);  // i is 1.1 m to the right of j
  EXPECT_GT(push.x(), 0.0);
  EXPECT_EQ(push.y(), 0.0);
  EXPECT_EQ(u_avoid_pair(c, r, Vec2(1.3, 0.0), 1.3).norm(), 0.0);  // beyond r_s + r_a
}

TEST(LineTerm, IsTheTangentAtTheLineApproachingSpeed) {
  ControllerParams c;
  CurveFrame f{Vec2::Zero(), Vec2(0.6, 0.8), Vec2(-0.8, 0.6), 0.0};
  EXPECT_NEAR((u_line(c, f) - Vec2(1.2, 1.6)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace tubeswarm
