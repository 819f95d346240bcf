#include "controller.hpp"

#include <cmath>

#include "barrier.hpp"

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
  EXPECT_EQ(u_density_scale(U4Scaling::Exact, 0.5, 2.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(u_density_scale(U4Scaling::Exact, 0.5, 1.0, 3.0), 1.0 / 3.0);
}

TEST(DensityScale, StepsTakeTheFirstFivePercentStepThatFits) {
  EXPECT_EQ(u_density_scale(U4Scaling::Steps, 0.5, 2.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(u_density_scale(U4Scaling::Steps, 0.5, 1.0, 3.0), 0.30);  // 0.35 * 3 > 1 >= 0.30 * 3
  EXPECT_DOUBLE_EQ(u_density_scale(U4Scaling::Steps, 0.5, 1.0, 1.01), 0.95);
  EXPECT_EQ(u_density_scale(U4Scaling::Steps, 0.5, 0.0, 1.0), 0.0);
}

TEST(DensityTerm, PointsDownTheDensityExcessAndNeverOutgrowsSafeNavigation) {
  ControllerParams c;
  const Vec2 u123(2.0, 0.0);
  const Vec2 u4 = u_density(c, 0.05, Vec2(0.0, 0.01), Vec2::Zero(), u123);
  EXPECT_LT(u4.y(), 0.0);  // denser above: move down
  EXPECT_NEAR(u4.x(), 0.0, 1e-15);
  EXPECT_NEAR(u4.norm(), 0.8, 1e-12);  // alpha |grad| / rho = 4 * 0.01 / 0.05, under |u123|
  const Vec2 big = u_density(c, 0.001, Vec2(0.0, 0.01), Vec2::Zero(), u123);
  EXPECT_NEAR(big.norm(), c.u4_cap * 2.0, 1e-12);  // the capped default: |u4| <= u4_cap |u123|, below |u123|
  EXPECT_LT(c.u4_cap, 1.0);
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

TEST(DensityScale, CappedKeepsAShareOfU123ForTheBarriersAtEveryRatio) {
  EXPECT_EQ(u_density_scale(U4Scaling::Capped, 0.7, 2.0, 1.4), 1.0);            // |u4| = c_max |u123|: kept whole
  EXPECT_DOUBLE_EQ(u_density_scale(U4Scaling::Capped, 0.7, 2.0, 2.0), 0.7);     // |u4| = |u123|: scaled to 0.7
  EXPECT_DOUBLE_EQ(u_density_scale(U4Scaling::Capped, 0.7, 1.0, 10.0), 0.07);
  EXPECT_EQ(u_density_scale(U4Scaling::Capped, 0.7, 0.0, 1.0), 0.0);
  // The worst case of exact scaling: u4 against u123 cancels it; capped leaves (1 - c_max) u123.
  ControllerParams c;
  const Vec2 u123(0.0, 5.0);  // say u3 pushing off the lower wall
  const Vec2 against = u_density(c, 0.01, Vec2(0.0, 1.0), Vec2::Zero(), u123);  // u4 = -400 e_y before scaling
  EXPECT_NEAR((u123 + against - (1.0 - c.u4_cap) * u123).norm(), 0.0, 1e-12);
  c.u4_scaling = U4Scaling::Exact;
  EXPECT_NEAR((u123 + u_density(c, 0.01, Vec2(0.0, 1.0), Vec2::Zero(), u123)).norm(), 0.0, 1e-12);
}

TEST(KeepTermEuclidean, OnAStraightWallEqualsTheSectionTerm) {
  ControllerParams c;
  c.k3 = 2.5;
  RobotParams r;
  const Tube t(Curve({CurvePiece::line({0, 0}, {10, 0})}, false), WidthProfile::constant(2.0), WidthProfile::constant(2.0));
  const Walls w(t);
  for (double lambda : {1.4, -1.45, 1.6}) {
    const Curvilinear q{5.0, lambda};
    const CurveFrame f = t.frame(5.0);
    const Vec2 e = u_keep_euclidean(c, r, t, w, f, q, Vec2(5.0, lambda));
    EXPECT_NEAR((e - u_keep(c, r, t, f, q)).norm(), 0.0, 1e-9) << lambda;
    // -k3 V_t'(d) along -sign(lambda) e_y, with d = 2 - |lambda|.
    const double d = 2.0 - std::abs(lambda);
    const double slope = keeping_barrier(d, r.safety_radius, r.avoidance_radius, c.eps_t, c.eps_s).slope;
    EXPECT_NEAR(e.y(), -2.5 * slope * (lambda > 0 ? -1.0 : 1.0), 1e-9);
    EXPECT_GT(std::abs(e.y()), 0.0);
  }
}

TEST(KeepTermEuclidean, OnASlopingWallPushesAlongTheWallsNormalNotTheCrossSection) {
  // The upper width falls from 2 m to 1.5 m over 10 m (a monotone table: dr/dl about -0.05 to -0.075).
  ControllerParams c;
  RobotParams r;
  const Tube t(Curve({CurvePiece::line({0, 0}, {10, 0})}, false),
               WidthProfile::table({0.0, 10.0}, {2.0, 1.5}), WidthProfile::constant(2.0));
  const Walls w(t);
  const Vec2 p(5.0, t.r_u(5.0).value - 0.55);  // d_t = 0.55, the wall 0.55 cos(atan 0.05) away
  const Curvilinear q = t.project(p);
  const Vec2 e = u_keep_euclidean(c, r, t, w, t.frame(q.l), q, p);
  const double slope = t.r_u(5.0).slope;  // dr/dl < 0
  ASSERT_LT(slope, 0.0);
  EXPECT_LT(e.y(), 0.0);
  // The wall y = r(x) has the inward normal (r', -1) / |.|: the push leans back against the flow.
  EXPECT_LT(e.x(), 0.0);
  EXPECT_NEAR(e.x() / e.y(), -slope, 0.005);
  const Vec2 s = u_keep(c, r, t, t.frame(q.l), q);
  EXPECT_EQ(s.x(), 0.0);  // the section term pushes along n_c only
  const double d = w.distance(p);
  EXPECT_NEAR(d, 0.55 / std::sqrt(1.0 + slope * slope), 1e-3);
  EXPECT_NEAR(e.norm(), -c.k3 * keeping_barrier(d, r.safety_radius, r.avoidance_radius, c.eps_t, c.eps_s).slope, 1e-6);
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
