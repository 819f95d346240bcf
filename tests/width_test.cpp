#include "width.hpp"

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

}  // namespace
}  // namespace tubeswarm
