#include "engine/controller.hpp"

#include <cmath>

#include "engine/density.hpp"
#include "tube/barrier.hpp"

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

// |u4| of about 1.4e155 squares past the largest double: the scaling must still see its true size, not inf
// (which scaled u4 to 0, the output of k4 = 0); beyond what a double holds, u4 is not finite and a fault.
TEST(DensityTerm, AHugeGainIsCappedNotLost) {
  ControllerParams c;
  c.k4 = 1e155;
  const Vec2 u123(2.0, 0.0);
  const Vec2 u4 = u_density(c, 0.05, Vec2(0.01, 0.01), Vec2::Zero(), u123);
  EXPECT_NEAR(u4.norm(), c.u4_cap * 2.0, 1e-12);
  EXPECT_NEAR(u4.x(), u4.y(), 1e-12);
  EXPECT_LT(u4.x(), 0.0);
  c.k4 = 1e308;
  EXPECT_FALSE(u_density(c, 1e-3, Vec2(1.0, 1.0), Vec2::Zero(), u123).allFinite());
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

// --- hand-worked magnitudes (model.md section 5) on a curved tube of varying width, gains other than 1 ---

// The cubic step and the barriers written out again from model.md, independently of barrier.cpp, at points
// where s(x) = 1 (d above 2 r_s x2 and r_s x2): V = sigma(d) / ((1 + eps) d - r).
double step_slope(double x, double d1, double d2) {  // d/dx of 3 u^2 - 2 u^3 in u = (d2 - x) / (d2 - d1)
  const double u = (d2 - x) / (d2 - d1);
  return (6.0 * u - 6.0 * u * u) * (-1.0 / (d2 - d1));
}
double step_value(double x, double d1, double d2) {
  const double u = (d2 - x) / (d2 - d1);
  return 3.0 * u * u - 2.0 * u * u * u;
}
double barrier_slope(double d, double r, double d2, double eps) {
  const double g = (1.0 + eps) * d - r;
  return step_slope(d, r, d2) / g - step_value(d, r, d2) * (1.0 + eps) / (g * g);
}

// An arc of radius 10 about the origin from (0, -10), counter-clockwise: at a = l / 10 from the start,
// t_c = (cos a, sin a) and n_c = (-sin a, cos a), towards the centre, so kappa = +0.1.
// Upper width (the centre's side) 1 + 0.05 l, lower width 2.
Tube quarter_arc_tube() {
  std::vector<double> r, dr;
  for (int k = 0; k <= 160; ++k) {
    r.push_back(1.0 + 0.05 * 0.1 * k);
    dr.push_back(0.05);
  }
  return Tube(Curve({CurvePiece::arc({0, 0}, 10.0, -M_PI / 2, M_PI / 2)}, false), WidthProfile::sampled(0.0, 0.1, r, dr),
              WidthProfile::constant(2.0));
}

TEST(HandWorked, LineTermIsK1AlongTheArcsTangent) {
  ControllerParams c;
  c.k1 = 1.7;
  const Tube t = quarter_arc_tube();
  const Vec2 u = u_line(c, t.frame(5.0));
  EXPECT_NEAR((u - 1.7 * Vec2(std::cos(0.5), std::sin(0.5))).norm(), 0.0, 1e-9);
}

TEST(HandWorked, AvoidanceTermHasTheBarriersMagnitudeAtMidRange) {
  ControllerParams c;
  c.k2 = 0.8;
  RobotParams r;  // r_s = 0.5, r_a = 0.7: V_m acts on d in (1, 1.2)
  const double d = 1.1;
  const Vec2 offset = d * Vec2(std::cos(M_PI / 6), std::sin(M_PI / 6));
  const double slope = barrier_slope(d, 1.0, 1.2, c.eps_m);  // -7.5 / 0.1 - 0.5 / 0.01, about -125
  EXPECT_NEAR(slope, -125.0, 0.01);
  const Vec2 expected = -0.8 * slope * offset / d;  // 100 m/s away from j
  EXPECT_NEAR((u_avoid_pair(c, r, offset, d) - expected).norm(), 0.0, 1e-6 * expected.norm());
}

TEST(HandWorked, KeepingTermOnACurvedTubeOfVaryingWidth) {
  ControllerParams c;
  c.k3 = 1.3;
  RobotParams r;
  const Tube t = quarter_arc_tube();
  const double l = 5.0, lambda = (1.0 + 0.05 * l) - 0.6;  // d_t = 0.6 from the upper wall
  const CurveFrame f = t.frame(l);
  const Vec2 n(-std::sin(0.5), std::cos(0.5));
  EXPECT_NEAR((f.normal - n).norm(), 0.0, 1e-9);
  EXPECT_NEAR(t.wall_gap({l, lambda}), 0.6, 1e-9);
  const double slope = barrier_slope(0.6, 0.5, 0.7, c.eps_t);
  // u3 = -k3 V_t' grad d_t with grad d_t = -n_c on the upper side: away from the centre, 162.5 m/s.
  const Vec2 expected = -1.3 * slope * (-n);
  EXPECT_NEAR(expected.norm(), 1.3 * 125.0, 0.05);
  EXPECT_NEAR((u_keep(c, r, t, f, {l, lambda}) - expected).norm(), 0.0, 1e-6 * expected.norm());
}

TEST(HandWorked, DensityTermWithTheDesiredDensitysGradientOnACurvedTubeOfVaryingWidth) {
  ControllerParams c;
  c.k4 = 2.5;
  const Tube t = quarter_arc_tube();
  const OccupiedRegion region = occupied_region(t, std::vector<double>{2.0, 8.0});
  // A = integral over [2, 8] of 2 r_c^2, r_c = (1 + 0.05 l + 2) / 2 = 1.5 + 0.025 l: (2 / 0.075) (1.7^3 - 1.55^3).
  const double A = 2.0 / 0.075 * (1.7 * 1.7 * 1.7 - 1.55 * 1.55 * 1.55);
  EXPECT_NEAR(region.A, A, 1e-6 * A);
  const double l = 5.0, lambda = 0.65;
  const CurveFrame f = t.frame(l);
  const DensitySample d = desired_density(t, region, {l, lambda}, f);
  // rho_d = r_c / A; grad rho_d = (r_c' / A) t_c / (1 - kappa lambda), kappa = 0.1.
  const Vec2 tangent(std::cos(0.5), std::sin(0.5));
  const Vec2 grad_rho_d = (0.025 / A) * tangent / (1.0 - 0.1 * lambda);
  EXPECT_NEAR(d.rho, 1.625 / A, 1e-9);
  EXPECT_NEAR((d.grad - grad_rho_d).norm(), 0.0, 1e-6 * grad_rho_d.norm());
  // u4 = -alpha (grad rho_hat - grad rho_d) / rho_hat, unscaled under a large u123.
  const double rho_hat = 0.05;
  const Vec2 grad_rho_hat(0.01, -0.02);
  const Vec2 expected = -2.5 * (grad_rho_hat - grad_rho_d) / rho_hat;
  const Vec2 u4 = u_density(c, rho_hat, grad_rho_hat, d.grad, Vec2(1000.0, 0.0));
  EXPECT_NEAR((u4 - expected).norm(), 0.0, 1e-12);
  EXPECT_GT((u4 - (-2.5 * grad_rho_hat / rho_hat)).norm(), 0.001) << "grad rho_d must count";
}

TEST(HandWorked, SaturationAndScalingAtTheirEdges) {
  EXPECT_EQ(saturate(Vec2(1.8, 2.4), 3.0), Vec2(1.8, 2.4));  // |u| = 3 exactly: kept
  const Vec2 over = saturate(Vec2(1.8, 2.4) * (1.0 + 1e-12), 3.0);
  EXPECT_NEAR(over.norm(), 3.0, 1e-12);
  EXPECT_EQ(u_density_scale(U4Scaling::Exact, 0.7, 2.0, 2.0), 1.0);     // |u4| = |u123|: within (1)
  EXPECT_EQ(u_density_scale(U4Scaling::Steps, 0.7, 2.0, 2.0), 1.0);
  EXPECT_EQ(u_density_scale(U4Scaling::Capped, 0.7, 2.0, 1.4), 1.0);   // |u4| = c_max |u123|: kept
  EXPECT_LT(u_density_scale(U4Scaling::Capped, 0.7, 2.0, 1.4 * (1.0 + 1e-12)), 1.0);
  EXPECT_EQ(u_density_scale(U4Scaling::Steps, 0.7, 1.0, 1.0 / 0.05), 0.05);  // the scan's last non-zero step
  EXPECT_EQ(u_density_scale(U4Scaling::Steps, 0.7, 1.0, 1.0 / 0.049), 0.0);
}

}  // namespace
}  // namespace tubeswarm
