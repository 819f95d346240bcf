#include "tube/regularity.hpp"

#include <cmath>
#include <sstream>

namespace tubeswarm {

namespace {

constexpr double kRegularityStep = 0.01;  // [m] l spacing of the local curvature check

std::string where(const Tube& tube, double l) {
  const Vec2 p = tube.frame(l).point;
  std::ostringstream s;
  s.precision(4);
  s << "l = " << l << " m (x = " << p.x() << ", y = " << p.y() << ")";
  return s.str();
}

}  // namespace

std::optional<std::string> regularity_violation(const Tube& tube, const Walls& walls) {
  // Locally, cross-sections on the inner side of a bend meet at the centre of curvature.
  for (double l : tube.samples(kRegularityStep)) {
    const double kappa = tube.frame(l).curvature;
    const double ru = tube.r_u(l).value, rd = tube.r_d(l).value;
    if (kappa * ru >= 1.0 || -kappa * rd >= 1.0) {
      std::ostringstream s;
      s << "the tube is not regular (Assumption 1): at " << where(tube, l)
        << " the curve bends with radius " << 1.0 / std::abs(kappa) << " m, smaller than the "
        << (kappa > 0 ? "upper width r_u = " : "lower width r_d = ") << (kappa > 0 ? ru : rd)
        << " m on the inner side, so neighbouring cross-sections intersect";
      return s.str();
    }
  }
  // Globally, the boundary (both walls and, on an open tube, C(0) and C(L)) must be simple.
  if (const auto hit = walls.first_self_intersection()) {
    std::ostringstream s;
    s << "the tube is not regular (Assumption 1): its boundary near " << where(tube, hit->first)
      << " crosses its boundary near " << where(tube, hit->second)
      << ", so cross-sections there intersect";
    return s.str();
  }
  return std::nullopt;
}

}  // namespace tubeswarm
