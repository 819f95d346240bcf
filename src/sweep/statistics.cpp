#include "sweep/statistics.hpp"

#include <cmath>
#include <limits>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace tubeswarm {

namespace {
constexpr double kConfidence = 0.95;
}  // namespace

SampleSummary summarize(const std::vector<double>& values) {
  SampleSummary s;
  double sum = 0.0;
  for (double v : values)
    if (!std::isnan(v)) {
      sum += v;
      ++s.n;
    }
  if (s.n == 0) return {0, kNaN, kNaN, kNaN, kNaN};
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) {
    s.sd = s.lo = s.hi = kNaN;
    return s;
  }
  double squares = 0.0;  // two passes: no cancellation for values far from zero
  for (double v : values)
    if (!std::isnan(v)) squares += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(squares / static_cast<double>(s.n - 1));
  const boost::math::students_t t(static_cast<double>(s.n - 1));
  const double half = boost::math::quantile(t, 0.5 + kConfidence / 2.0) * s.sd / std::sqrt(static_cast<double>(s.n));
  s.lo = s.mean - half;
  s.hi = s.mean + half;
  return s;
}

Proportion wilson(long k, long n) {
  if (n <= 0) return {k, n, kNaN, kNaN, kNaN};
  const double z = boost::math::quantile(boost::math::normal(), 0.5 + kConfidence / 2.0);
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  // Wilson's score interval: (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n).
  const double centre = (p + z2 / (2.0 * nn)) / (1.0 + z2 / nn);
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / (1.0 + z2 / nn);
  return {k, n, p, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace tubeswarm
