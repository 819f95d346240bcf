// A width profile r(l) of the tube (r_u or r_d), C^1 in l (model.md section 1).
#pragma once

#include <array>
#include <vector>

#include "barrier.hpp"

namespace tubeswarm {

class WidthProfile {
 public:
  WidthProfile() = default;
  static WidthProfile constant(double r);
  // Knots (l_k, r_k): between two knots r moves from r_k to r_{k+1} along the cubic step sigma of
  // model.md section 5 (zero slope at the knots), as the paper's widths do; constant outside the knots.
  static WidthProfile piecewise(std::vector<double> at, std::vector<double> r);
  // Knots (l_k, r_k) joined by the monotone C^1 cubic interpolant of Fritsch and Carlson (no overshoot).
  static WidthProfile table(std::vector<double> at, std::vector<double> r);
  // Cubic Hermite on a uniform grid l_0 + k step with values r_k and slopes dr_k (a sampled expression).
  static WidthProfile sampled(double l0, double step, std::vector<double> r, std::vector<double> dr);

  // r(l) [m] and dr/dl; constant beyond the first and last knots.
  Jet at(double l) const;

 private:
  enum class Kind { Constant, Piecewise, Hermite };
  Kind kind_ = Kind::Constant;
  std::vector<double> at_;     // [m] knot positions, increasing
  std::vector<double> r_;      // [m] knot values
  std::vector<double> slope_;  // Hermite: dr/dl at the knots
  std::vector<std::array<double, 4>> step_;  // Piecewise: r in cell k as a cubic a l^3 + b l^2 + c l + d
  bool uniform_ = false;       // Hermite knots equally spaced (direct cell lookup)
};

}  // namespace tubeswarm
