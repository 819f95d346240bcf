#include "tube/curve.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

namespace tubeswarm {
namespace {

TEST(Curve, LineFrameIsExact) {
  const Curve c({CurvePiece::line({1, 1}, {4, 5})}, false);
  EXPECT_DOUBLE_EQ(c.length(), 5.0);
  const CurveFrame f = c.frame(2.5);
  EXPECT_NEAR(f.point.x(), 2.5, 1e-15);
  EXPECT_NEAR(f.point.y(), 3.0, 1e-15);
  EXPECT_NEAR(f.normal.x(), -0.8, 1e-15);  // t = (0.6, 0.8) turned +90 degrees
  EXPECT_EQ(f.curvature, 0.0);
}

TEST(Curve, ArcHasSignedCurvatureAndArcLength) {
  const Curve left({CurvePiece::arc({0, 0}, 2.0, -M_PI / 2, M_PI)}, false);  // from (0,-2) CCW to (0,2)
  EXPECT_NEAR(left.length(), 2.0 * M_PI, 1e-12);
  EXPECT_NEAR(left.frame(1.0).curvature, 0.5, 1e-15);
  EXPECT_NEAR(left.frame(M_PI).point.x(), 2.0, 1e-12);  // quarter turn: (2, 0)
  const Curve right({CurvePiece::arc({0, 0}, 2.0, M_PI / 2, -M_PI)}, false);
  EXPECT_NEAR(right.frame(1.0).curvature, -0.5, 1e-15);
}

TEST(Curve, OpenCurveContinuesStraightPastItsEnds) {
  const Curve c({CurvePiece::arc({0, 0}, 1.0, -M_PI / 2, M_PI / 2)}, false);  // ends at (1, 0) heading +y
  const CurveFrame f = c.frame(c.length() + 0.5);
  EXPECT_NEAR(f.point.x(), 1.0, 1e-12);
  EXPECT_NEAR(f.point.y(), 0.5, 1e-12);
  EXPECT_EQ(f.curvature, 0.0);
}

TEST(Curve, LoopWrapsArcLength) {
  const Curve c({CurvePiece::arc({0, 0}, 1.0, 0.0, 2.0 * M_PI)}, true);
  EXPECT_NEAR((c.frame(0.3).point - c.frame(0.3 + 2.0 * M_PI).point).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c.frame(-0.3).point - c.frame(2.0 * M_PI - 0.3).point).norm(), 0.0, 1e-12);
}

TEST(Spline, YOfXPassesThroughItsKnotsWithTheClampedSlopes) {
  const std::vector<Vec2> knots{{0, 0}, {10, 1}, {20, -1}, {30, 0}};
  const Curve c(spline_y_of_x(knots, 0.0, 0.0), false);
  for (const Vec2& k : knots) {
    const auto l = c.first_crossing(0, k.x());
    ASSERT_TRUE(l);
    EXPECT_NEAR(c.point(*l).y(), k.y(), 1e-9);
  }
  EXPECT_NEAR(c.frame(0.0).tangent.y(), 0.0, 1e-15);
  EXPECT_NEAR(c.frame(c.length()).tangent.y(), 0.0, 1e-15);
}

TEST(Spline, ArcLengthParametrisationHasUnitSpeed) {
  const Curve c(spline_y_of_x({{0, 0}, {10, 1}, {20, -1}, {30, 0}}, 0.0, 0.0), false);
  // Consecutive points dl apart are dl apart in the plane, to second order.
  const double dl = 1e-4;
  for (double l = 0.5; l < c.length(); l += 1.7)
    EXPECT_NEAR((c.point(l + dl) - c.point(l)).norm(), dl, 1e-10) << "l = " << l;
  // Total length against a fine polyline.
  double polyline = 0.0;
  Vec2 prev(0.0, 0.0);
  for (int k = 1; k <= 200000; ++k) {
    const Vec2 p = c.point(c.length() * k / 200000.0);
    polyline += (p - prev).norm();
    prev = p;
  }
  EXPECT_NEAR(polyline, c.length(), 1e-7);
}

TEST(Spline, CurvatureMatchesTheTurningOfTheTangent) {
  const Curve c(spline_y_of_x({{0, 0}, {10, 1}, {20, -1}, {30, 0}}, 0.0, 0.0), false);
  const double dl = 1e-5;
  for (double l = 1.0; l < c.length() - 1.0; l += 2.3) {
    const Vec2 t0 = c.frame(l - dl).tangent, t1 = c.frame(l + dl).tangent;
    const double turning = std::atan2(cross(t0, t1), t0.dot(t1)) / (2.0 * dl);
    EXPECT_NEAR(c.frame(l).curvature, turning, 1e-6) << "l = " << l;
  }
}

TEST(Spline, ParametricCircleThroughManyPointsIsNearlyACircle) {
  std::vector<Vec2> p;
  for (int k = 0; k <= 64; ++k) p.push_back({3.0 * std::cos(M_PI * k / 64), 3.0 * std::sin(M_PI * k / 64)});
  const Curve c(spline_parametric(p, Vec2(0, 1), Vec2(0, -1)), false);
  EXPECT_NEAR(c.length(), 3.0 * M_PI, 1e-5);
  EXPECT_NEAR(c.frame(c.length() / 2).curvature, 1.0 / 3.0, 1e-4);
}

TEST(Curve, FirstCrossingFindsTheFirstOfSeveral) {
  const Curve c({CurvePiece::arc({0, 0}, 1.0, -M_PI, 2.0 * M_PI)}, false);  // from (-1, 0) round CCW
  const auto l = c.first_crossing(0, 0.0);  // x = 0 first at (0, -1), a quarter turn in
  ASSERT_TRUE(l);
  EXPECT_NEAR(*l, M_PI / 2, 1e-9);
  EXPECT_FALSE(c.first_crossing(0, 5.0));
}

// The scan that first_crossing skips ahead of: every 1 cm sample, then 60 bisections of the first bracket.
std::optional<double> plain_first_crossing(const Curve& c, int axis, double value) {
  const int n = std::max(1, static_cast<int>(std::ceil(c.length() / 0.01)));
  const double step = c.length() / n;
  double a = 0.0, fa = c.point(0.0)[axis] - value;
  if (fa == 0.0) return 0.0;
  for (int k = 1; k <= n; ++k) {
    double b = k * step;
    const double fb = c.point(b)[axis] - value;
    if (fb == 0.0) return b;
    if ((fa < 0.0) != (fb < 0.0)) {
      for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (a + b), fm = c.point(m)[axis] - value;
        if ((fa < 0.0) == (fm < 0.0)) {
          a = m;
          fa = fm;
        } else {
          b = m;
        }
      }
      return 0.5 * (a + b);
    }
    a = b;
    fa = fb;
  }
  return std::nullopt;
}

TEST(Curve, FirstCrossingSkipsPiecesAwayFromTheValueAndFindsWhatTheFullScanFinds) {
  std::vector<CurvePiece> pieces = spline_y_of_x({{0, 0}, {10, 1}, {20, -1}, {30, 0}}, 0.0, 0.0);
  pieces.push_back(CurvePiece::line({30, 0}, {50, 0}));
  pieces.push_back(CurvePiece::arc({50, 5}, 5.0, -M_PI / 2, M_PI));  // up and back to x = 50 at y = 10
  pieces.push_back(CurvePiece::line({50, 10}, {20, 10}));
  const Curve c(pieces, false);
  int found = 0;
  for (int axis : {0, 1})
    for (double value = -3.0; value <= 57.0; value += 0.37) {
      const auto fast = c.first_crossing(axis, value), plain = plain_first_crossing(c, axis, value);
      ASSERT_EQ(fast.has_value(), plain.has_value()) << axis << " " << value;
      if (!fast) continue;
      EXPECT_EQ(*fast, *plain) << axis << " " << value;  // the same bits
      ++found;
    }
  EXPECT_GT(found, 100);
  EXPECT_EQ(*c.first_crossing(0, 50.0), *plain_first_crossing(c, 0, 50.0));  // at a piece boundary
}

}  // namespace
}  // namespace tubeswarm
