// The statistics of a point's repetitions: mean, standard deviation and the 95 % interval of the mean
// (Student's t), and a proportion with its Wilson 95 % score interval. Quantiles from Boost.Math.
#pragma once

#include <limits>
#include <vector>

namespace tubeswarm {

// A value the tables leave empty (a statistic of fewer than two values, a run with no exit).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SampleSummary {
  long n = 0;
  double mean = 0.0, sd = 0.0;    // sd: the sample standard deviation (n - 1); NaN for n < 2
  double lo = 0.0, hi = 0.0;      // mean -+ t(0.975, n - 1) sd / sqrt(n); NaN for n < 2
};

// NaN values (a run with no exit has no first exit time) are left out.
SampleSummary summarize(const std::vector<double>& values);

struct Proportion {
  long k = 0, n = 0;
  double p = 0.0, lo = 0.0, hi = 0.0;  // k / n and Wilson's 95 % interval; NaN for n = 0
};

Proportion wilson(long k, long n);

}  // namespace tubeswarm
