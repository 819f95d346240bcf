#include "tube/barrier.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tubeswarm {
namespace {

constexpr double kStep = 1e-7;  // finite-difference step

double central_difference(auto&& f, double x) { return (f(x + kStep) - f(x - kStep)) / (2.0 * kStep); }

TEST(CubicStep, IsOneBeforeZeroAfterAndMonotoneBetween) {
  EXPECT_EQ(cubic_step(0.9, 1.0, 1.7).value, 1.0);
  EXPECT_EQ(cubic_step(1.8, 1.0, 1.7).value, 0.0);
  EXPECT_NEAR(cubic_step(1.35, 1.0, 1.7).value, 0.5, 1e-12);  // symmetric about the midpoint
  double previous = 1.0;
  for (double x = 1.0; x <= 1.7; x += 0.01) {
    const double v = cubic_step(x, 1.0, 1.7).value;
    EXPECT_LE(v, previous + 1e-15);
    previous = v;
  }
}

TEST(CubicStep, IsContinuousWithContinuousSlopeAtBothEnds) {
  for (double d : {1.0, 1.7}) {
    EXPECT_NEAR(cubic_step(d - 1e-9, 1.0, 1.7).value, cubic_step(d + 1e-9, 1.0, 1.7).value, 1e-8);
    EXPECT_NEAR(cubic_step(d - 1e-9, 1.0, 1.7).slope, 0.0, 1e-7);
    EXPECT_NEAR(cubic_step(d + 1e-9, 1.0, 1.7).slope, 0.0, 1e-7);
  }
}

TEST(CubicStep, SlopeMatchesFiniteDifferences) {
  for (double x = 1.01; x < 1.7; x += 0.07)
    EXPECT_NEAR(cubic_step(x, 1.0, 1.7).slope,
                central_difference([](double v) { return cubic_step(v, 1.0, 1.7).value; }, x), 1e-6);
}

TEST(SmoothSaturation, JoinsTheLineTheArcAndOneWithMatchingSlopes) {
  const double eps = 0.2;  // large enough to see the arc
  const double x2 = 1.0 + eps / std::tan(67.5 * M_PI / 180.0);
  const double x1 = x2 - eps * std::sin(M_PI / 4.0);
  for (double x : {x1, x2}) {
    const Jet below = smooth_saturation(x - 1e-9, eps), above = smooth_saturation(x + 1e-9, eps);
    EXPECT_NEAR(below.value, above.value, 1e-8) << "value jumps at " << x;
    EXPECT_NEAR(below.slope, above.slope, 1e-4) << "slope jumps at " << x;
  }
  EXPECT_EQ(smooth_saturation(0.5, eps).value, 0.5);
  EXPECT_EQ(smooth_saturation(2.0, eps).value, 1.0);
  for (double x = x1 + 0.001; x < x2; x += 0.005)
    EXPECT_NEAR(smooth_saturation(x, eps).slope,
                central_difference([&](double v) { return smooth_saturation(v, eps).value; }, x), 1e-5);
}

TEST(AvoidanceBarrier, SlopeMatchesFiniteDifferencesAndIsNegative) {
  const double rs = 0.5, ra = 0.7;
  for (double d = 1.02; d < rs + ra; d += 0.013) {
    const Jet vm = avoidance_barrier(d, rs, ra, 1e-6, 1e-6);
    const double fd = central_difference([&](double v) { return avoidance_barrier(v, rs, ra, 1e-6, 1e-6).value; }, d);
    EXPECT_NEAR(vm.slope, fd, 1e-5 * std::max(1.0, std::abs(fd))) << "d = " << d;
    EXPECT_LT(vm.slope, 0.0);
  }
  EXPECT_EQ(avoidance_barrier(1.21, rs, ra, 1e-6, 1e-6).value, 0.0);  // beyond r_s + r_a: no effect
}

TEST(AvoidanceBarrier, GrowsWithoutBoundAsRobotsApproachTouching) {
  const double rs = 0.5, ra = 0.7;
  EXPECT_GT(avoidance_barrier(1.0 + 1e-4, rs, ra, 1e-6, 1e-6).value, 1e3);
  EXPECT_GT(avoidance_barrier(1.0 + 1e-4, rs, ra, 1e-6, 1e-6).value, avoidance_barrier(1.01, rs, ra, 1e-6, 1e-6).value);
}

TEST(KeepingBarrier, SlopeMatchesFiniteDifferencesAndVanishesBeyondTheAvoidanceRadius) {
  const double rs = 0.5, ra = 0.7;
  for (double d = 0.51; d < ra; d += 0.011) {
    const Jet vt = keeping_barrier(d, rs, ra, 1e-6, 1e-6);
    const double fd = central_difference([&](double v) { return keeping_barrier(v, rs, ra, 1e-6, 1e-6).value; }, d);
    EXPECT_NEAR(vt.slope, fd, 1e-5 * std::max(1.0, std::abs(fd))) << "d_t = " << d;
  }
  EXPECT_EQ(keeping_barrier(0.71, rs, ra, 1e-6, 1e-6).value, 0.0);
}

}  // namespace
}  // namespace tubeswarm
