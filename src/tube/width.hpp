// A width profile r(l) of the tube (r_u or r_d), C^1 in l (model.md section 1).
#pragma once

#include <array>
#include <vector>

#include "tube/barrier.hpp"

namespace tubeswarm {

// How a width goes from one value to the next over a piece (width pieces: of docs/scene-format.md), as
// s(t) on t in [0, 1], r = r0 + (r1 - r0) s(t).
enum class WidthShape {
  Constant,      // r0 throughout (r1 = r0)
  Linear,        // s = t: continuous, but its slope jumps at the piece's ends (C^0 only)
  Cosine,        // s = (1 - cos(pi t)) / 2: zero slope at both ends
  Smoothstep,    // s = 3t^2 - 2t^3, the paper's cubic step sigma
  Smootherstep,  // s = 6t^5 - 15t^4 + 10t^3: zero slope and curvature at both ends
};

class WidthProfile {
 public:
  WidthProfile() = default;
  static WidthProfile constant(double r);
  // Knots (l_k, r_k): between two knots r moves from r_k to r_{k+1} along the cubic step sigma of
  // model.md section 5 (zero slope at the knots), as the paper's widths do; constant outside the knots.
  static WidthProfile piecewise(std::vector<double> at, std::vector<double> r);
  // Knots (l_k, r_k) joined by the monotone C^1 cubic interpolant of Fritsch and Carlson (no overshoot).
  static WidthProfile table(std::vector<double> at, std::vector<double> r);
  // Knots (l_k, r_k) joined over piece k by shapes[k] (shapes.size() = at.size() - 1).
  static WidthProfile shaped(std::vector<double> at, std::vector<double> r, std::vector<WidthShape> shapes);
  // Cubic Hermite on a uniform grid l_0 + k step with values r_k and slopes dr_k (a sampled expression).
  static WidthProfile sampled(double l0, double step, std::vector<double> r, std::vector<double> dr);

  // r(l) [m] and dr/dl; constant beyond the first and last knots.
  Jet at(double l) const;

 private:
  enum class Kind { Constant, Piecewise, Hermite, Shaped };
  Kind kind_ = Kind::Constant;
  std::vector<double> at_;     // [m] knot positions, increasing
  std::vector<double> r_;      // [m] knot values
  std::vector<double> slope_;  // Hermite: dr/dl at the knots
  std::vector<std::array<double, 4>> step_;  // Piecewise: r in cell k as a cubic a l^3 + b l^2 + c l + d
  std::vector<WidthShape> shapes_;  // Shaped: piece k's shape
  bool uniform_ = false;       // Hermite knots equally spaced (direct cell lookup)
};

}  // namespace tubeswarm
