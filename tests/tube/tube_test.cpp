#include "tube/tube.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tube/regularity.hpp"
#include "tube/walls.hpp"

namespace tubeswarm {
namespace {

Tube straight(double length, double radius) {
  return Tube(Curve({CurvePiece::line({0, 0}, {length, 0})}, false), WidthProfile::constant(radius),
              WidthProfile::constant(radius));
}

// An arc of radius R around the origin from angle -90 degrees, turning left by `sweep`.
Tube arc_tube(double R, double sweep, double width, bool closed = false) {
  return Tube(Curve({CurvePiece::arc({0, 0}, R, -M_PI / 2, sweep)}, closed), WidthProfile::constant(width),
              WidthProfile::constant(width));
}

Tube paper_like_spline() {
  return Tube(Curve(spline_y_of_x({{0, 0}, {10, 1}, {20, -1}, {30, 0}}, 0.0, 0.0), false),
              WidthProfile::constant(3.0), WidthProfile::constant(3.0));
}

TEST(Projection, OnALineIsTheCoordinates) {
  const Tube t = straight(10.0, 2.0);
  const Curvilinear q = t.project(Vec2(3.7, -1.2));
  EXPECT_NEAR(q.l, 3.7, 1e-12);
  EXPECT_NEAR(q.lambda, -1.2, 1e-12);
}

TEST(Projection, OnAnArcIsAngleAndRadialOffset) {
  const double R = 10.0;
  const Tube t = arc_tube(R, M_PI, 3.0);
  for (double theta : {-1.2, -0.3, 0.4, 1.3}) {
    for (double rho : {7.5, 9.0, 11.0, 12.9}) {
      const Vec2 p(rho * std::cos(theta), rho * std::sin(theta));
      const Curvilinear q = t.project(p);
      EXPECT_NEAR(q.l, R * (theta + M_PI / 2), 1e-9);
      EXPECT_NEAR(q.lambda, R - rho, 1e-9);  // n_c points to the centre on a left turn
      const Curvilinear warm = t.project(p, q.l + 0.7);
      EXPECT_NEAR(warm.l, q.l, 1e-9);
    }
  }
}

TEST(Projection, OnASplineFindsThePerpendicularFootNearestThePoint) {
  const Tube t = paper_like_spline();
  // Brute force: the nearest of dense curve samples, which in a regular tube is the foot.
  for (const Vec2& p : {Vec2(3.1, 2.2), Vec2(12.0, -1.5), Vec2(19.5, 0.4), Vec2(25.0, -2.7)}) {
    double best_l = 0.0, best_d = INFINITY;
    for (double l = 0.0; l <= t.length(); l += 1e-4) {
      const double d = (t.frame(l).point - p).norm();
      if (d < best_d) {
        best_d = d;
        best_l = l;
      }
    }
    const Curvilinear q = t.project(p);
    EXPECT_NEAR(q.l, best_l, 2e-4);
    const CurveFrame f = t.frame(q.l);
    EXPECT_NEAR((p - f.point).dot(f.tangent), 0.0, 1e-9);  // on the cross-section through l
    EXPECT_NEAR(std::abs(q.lambda), best_d, 1e-6);
    EXPECT_NEAR((f.point + q.lambda * f.normal - p).norm(), 0.0, 1e-9);
  }
}

TEST(Projection, WarmStartFromFarAwayFallsBackToTheGlobalAnswer) {
  const Tube t = paper_like_spline();
  const Vec2 p(19.5, 0.4);
  const Curvilinear global = t.project(p);
  for (double guess : {0.0, 5.0, 29.0, -3.0, 60.0}) {
    const Curvilinear warm = t.project(p, guess);
    EXPECT_NEAR(warm.l, global.l, 1e-9) << "guess " << guess;
    EXPECT_NEAR(warm.lambda, global.lambda, 1e-9);
  }
}

TEST(Projection, OnAClosedLoopWrapsAround) {
  const double R = 10.0;
  const Tube t = arc_tube(R, 2.0 * M_PI, 2.0, true);
  const double L = 2.0 * M_PI * R;
  // Just before the start (angle -90 degrees): l is near L, not negative.
  const double theta = -M_PI / 2 - 0.05;
  const Curvilinear q = t.project(Vec2(9.0 * std::cos(theta), 9.0 * std::sin(theta)));
  EXPECT_NEAR(q.l, L - 0.05 * R, 1e-9);
  EXPECT_NEAR(q.lambda, 1.0, 1e-9);
  // A warm start across the seam.
  const Curvilinear warm = t.project(Vec2(9.0 * std::cos(theta), 9.0 * std::sin(theta)), 0.2);
  EXPECT_NEAR(warm.l, q.l, 1e-9);
}

TEST(Projection, BeyondTheExitContinuesStraight) {
  const Tube t = straight(10.0, 2.0);
  const Curvilinear q = t.project(Vec2(10.4, 0.5), 9.9);
  EXPECT_NEAR(q.l, 10.4, 1e-12);
  EXPECT_FALSE(t.contains(q));
}

TEST(GradL, MatchesFiniteDifferencesOfTheProjection) {
  const double h = 1e-6;
  for (const Tube& t : {paper_like_spline(), arc_tube(6.0, M_PI, 2.5)}) {
    for (double l : {2.0, 5.5, 9.0}) {
      for (double lambda : {-1.8, 0.0, 1.3}) {
        const CurveFrame f = t.frame(l);
        const Vec2 p = f.point + lambda * f.normal;
        const Vec2 g = t.grad_l(t.project(p));
        const double dx = (t.project(p + Vec2(h, 0), l).l - t.project(p - Vec2(h, 0), l).l) / (2 * h);
        const double dy = (t.project(p + Vec2(0, h), l).l - t.project(p - Vec2(0, h), l).l) / (2 * h);
        EXPECT_NEAR(g.x(), dx, 1e-6) << "l " << l << " lambda " << lambda;
        EXPECT_NEAR(g.y(), dy, 1e-6);
      }
    }
  }
}

TEST(Tube, AreaOfAStraightTubeAndOfAnAnnulus) {
  EXPECT_NEAR(straight(10.0, 2.0).area(), 40.0, 1e-9);
  // A closed circle of radius 10 with widths 2: the annulus between radii 8 and 12.
  EXPECT_NEAR(arc_tube(10.0, 2.0 * M_PI, 2.0, true).area(), M_PI * (144.0 - 64.0), 1e-9);
}

TEST(Tube, FlowIntegralIsTheIntegralOfTwiceTheRadiusSquared) {
  const Tube t = straight(10.0, 2.0);
  EXPECT_NEAR(t.flow_integral(1.0, 3.0), 16.0, 1e-12);
  const Tube loop = arc_tube(10.0, 2.0 * M_PI, 2.0, true);
  const double L = loop.length();
  EXPECT_NEAR(loop.flow_integral(L - 1.0, L + 2.0), 8.0 * 3.0, 1e-9);  // across the seam
}

TEST(Tube, NarrowSectionsAreWhereTheRadiusAdmitsOneRobot) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {30, 0})}, false),
               WidthProfile::piecewise({5.0, 15.0, 25.0}, {5.0, 0.8, 5.0}),
               WidthProfile::piecewise({5.0, 15.0, 25.0}, {5.0, 0.8, 5.0}));
  const auto narrow = t.narrow_sections(0.5);
  ASSERT_EQ(narrow.size(), 1u);
  EXPECT_NEAR(narrow[0].at, 15.0, 0.01);
  EXPECT_NEAR(narrow[0].min_radius, 0.8, 1e-9);
  EXPECT_GT(narrow[0].from, 5.0);
  EXPECT_LT(narrow[0].to, 25.0);
  EXPECT_NEAR(narrow[0].from + narrow[0].to, 30.0, 0.02);  // symmetric
}

TEST(Regularity, ARadiusOfCurvatureBelowTheWidthIsRejectedWithItsPlace) {
  const Tube tight = arc_tube(1.0, M_PI, 1.5), loose = arc_tube(2.0, M_PI, 1.5);
  const auto why = regularity_violation(tight, Walls(tight));
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("upper width"), std::string::npos) << *why;
  EXPECT_NE(why->find("l = "), std::string::npos);
  EXPECT_FALSE(regularity_violation(loose, Walls(loose)));
}

TEST(Regularity, ACurveThatCrossesItselfIsRejected) {
  // Along +x, round a 270-degree left turn, then down across the first line at x = 7.
  const Tube t(Curve({CurvePiece::line({0, 0}, {10, 0}), CurvePiece::arc({10, 3}, 3.0, -M_PI / 2, 1.5 * M_PI),
                      CurvePiece::line({7, 3}, {7, -5})},
                     false),
               WidthProfile::constant(1.0), WidthProfile::constant(1.0));
  const auto why = regularity_violation(t, Walls(t));
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("crosses"), std::string::npos) << *why;
}

}  // namespace
}  // namespace tubeswarm
