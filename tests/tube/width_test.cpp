#include "tube/width.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tubeswarm {
namespace {

TEST(Width, PiecewiseIsThePapersSmoothTransition) {
  const WidthProfile w = WidthProfile::piecewise({10.0, 20.0, 30.0}, {5.0, 0.8, 5.0});
  EXPECT_EQ(w.at(5.0).value, 5.0);
  EXPECT_NEAR(w.at(20.0).value, 0.8, 1e-12);
  EXPECT_NEAR(w.at(15.0).value, 0.8 + 4.2 * 0.5, 1e-12);  // r = 0.8 + 4.2 sigma(l; l2, l3)
  EXPECT_NEAR(w.at(25.0).value, w.at(15.0).value, 1e-12);  // the rise mirrors the fall
  for (double l : {10.0, 20.0, 30.0}) {  // C^1 at the knots, with zero slope there
    EXPECT_NEAR(w.at(l - 1e-9).value, w.at(l + 1e-9).value, 1e-8);
    EXPECT_NEAR(w.at(l - 1e-9).slope, 0.0, 1e-7);
    EXPECT_NEAR(w.at(l + 1e-9).slope, 0.0, 1e-7);
  }
  const double h = 1e-6;
  for (double l = 10.5; l < 30.0; l += 1.3)
    EXPECT_NEAR(w.at(l).slope, (w.at(l + h).value - w.at(l - h).value) / (2 * h), 1e-6);
}

TEST(Width, TableInterpolatesThroughItsKnotsWithoutOvershoot) {
  const WidthProfile w = WidthProfile::table({0.0, 4.0, 6.0, 10.0}, {2.0, 2.0, 1.0, 3.0});
  EXPECT_DOUBLE_EQ(w.at(4.0).value, 2.0);
  EXPECT_DOUBLE_EQ(w.at(6.0).value, 1.0);
  for (double l = 0.0; l <= 10.0; l += 0.01) {
    EXPECT_LE(w.at(l).value, 3.0 + 1e-12);
    EXPECT_GE(w.at(l).value, 1.0 - 1e-12);
  }
  for (double l : {4.0, 6.0})  // C^1 at the inner knots
    EXPECT_NEAR(w.at(l - 1e-9).slope, w.at(l + 1e-9).slope, 1e-6);
}

TEST(Width, SampledHermiteReproducesASmoothFunction) {
  std::vector<double> r, dr;
  for (int k = 0; k <= 100; ++k) {
    r.push_back(2.0 + std::sin(0.1 * k));
    dr.push_back(std::cos(0.1 * k));
  }
  const WidthProfile w = WidthProfile::sampled(0.0, 0.1, r, dr);
  for (double l = 0.03; l < 10.0; l += 0.37) {
    EXPECT_NEAR(w.at(l).value, 2.0 + std::sin(l), 1e-6);
    EXPECT_NEAR(w.at(l).slope, std::cos(l), 1e-4);
  }
}

TEST(Width, NamedPiecesFollowTheirShapesAndTheirSlopes) {
  // 3 m to 10, then down to 1 m by each shape in turn over 10 m, back up, ...
  const WidthProfile w = WidthProfile::shaped({0, 10, 20, 30, 40, 50}, {3, 3, 1, 3, 1, 3},
                                              {WidthShape::Constant, WidthShape::Cosine, WidthShape::Linear,
                                               WidthShape::Smoothstep, WidthShape::Smootherstep});
  EXPECT_DOUBLE_EQ(w.at(5).value, 3.0);
  EXPECT_DOUBLE_EQ(w.at(15).value, 2.0);                             // every shape passes its midpoint at t = 1/2
  EXPECT_NEAR(w.at(12.5).value, 3.0 - 2.0 * 0.5 * (1 - std::cos(M_PI / 4)), 1e-12);  // (1 - cos(pi t)) / 2
  EXPECT_NEAR(w.at(22.5).value, 1.5, 1e-12);                         // linear
  EXPECT_NEAR(w.at(32.5).value, 3.0 - 2.0 * (3 * 0.0625 - 2 * 0.015625), 1e-12);  // 3t^2 - 2t^3 at t = 1/4
  EXPECT_NEAR(w.at(42.5).value, 1.0 + 2.0 * (6 * std::pow(0.25, 5) - 15 * std::pow(0.25, 4) + 10 * std::pow(0.25, 3)), 1e-12);
  EXPECT_DOUBLE_EQ(w.at(60).value, 3.0);
  for (double l : {12.5, 17.0, 22.5, 32.5, 47.0}) {
    const double h = 1e-6;
    EXPECT_NEAR(w.at(l).slope, (w.at(l + h).value - w.at(l - h).value) / (2 * h), 1e-6) << "at l = " << l;
  }
  // Zero slope where cosine, smoothstep and smootherstep pieces meet their neighbours; linear's jumps.
  EXPECT_NEAR(w.at(10.0 + 1e-9).slope, 0.0, 1e-6);
  EXPECT_NEAR(w.at(40.0 - 1e-9).slope, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(w.at(25).slope, 0.2);
}

}  // namespace
}  // namespace tubeswarm
