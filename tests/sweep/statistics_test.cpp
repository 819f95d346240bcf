#include "sweep/statistics.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tubeswarm {
namespace {

TEST(Statistics, MeanStandardDeviationAndTheStudentTInterval) {
  const SampleSummary s = summarize({1.0, 2.0, 3.0, NAN});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);
  // t(0.975, 2) = 4.302653: the half-width is 4.302653 / sqrt(3).
  EXPECT_NEAR(s.hi - s.mean, 4.302653 / std::sqrt(3.0), 1e-6);
  EXPECT_NEAR(s.mean - s.lo, 4.302653 / std::sqrt(3.0), 1e-6);
  const SampleSummary one = summarize({5.0});
  EXPECT_DOUBLE_EQ(one.mean, 5.0);
  EXPECT_TRUE(std::isnan(one.sd) && std::isnan(one.lo));
  EXPECT_EQ(summarize({}).n, 0);
  const SampleSummary same = summarize({4.0, 4.0, 4.0});
  EXPECT_DOUBLE_EQ(same.lo, 4.0);
  EXPECT_DOUBLE_EQ(same.hi, 4.0);
}

TEST(Statistics, WilsonsIntervalAtTheEdgesAndTheMiddle) {
  const Proportion none = wilson(0, 20);
  EXPECT_DOUBLE_EQ(none.p, 0.0);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.1611, 1e-4);  // z^2 / (n + z^2) with z = 1.959964
  const Proportion half = wilson(10, 20);
  EXPECT_NEAR(half.lo, 0.2993, 1e-4);
  EXPECT_NEAR(half.hi, 0.7007, 1e-4);
  const Proportion all = wilson(20, 20);
  EXPECT_NEAR(all.lo, 1.0 - 0.1611, 1e-4);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  EXPECT_TRUE(std::isnan(wilson(0, 0).p));
}

}  // namespace
}  // namespace tubeswarm
