#include "tube/barrier.hpp"

#include <cmath>
#include <numbers>

namespace tubeswarm {

Jet cubic_step(double x, double d1, double d2) {
  if (x <= d1) return {1.0, 0.0};
  if (x >= d2) return {0.0, 0.0};
  const double q = (d1 - d2) * (d1 - d2) * (d1 - d2);
  const double a = -2.0 / q;
  const double b = 3.0 * (d1 + d2) / q;
  const double c = -6.0 * d1 * d2 / q;
  const double d = d2 * d2 * (3.0 * d1 - d2) / q;
  return {((a * x + b) * x + c) * x + d, (3.0 * a * x + 2.0 * b) * x + c};
}

Jet smooth_saturation(double x, double eps_s) {
  // x2 = 1 + eps_s / tan(67.5 deg), x1 = x2 - eps_s sin(45 deg), in degrees as the paper means.
  const double x2 = 1.0 + eps_s / std::tan(67.5 * std::numbers::pi / 180.0);
  const double x1 = x2 - eps_s * std::sin(std::numbers::pi / 4.0);
  if (x <= x1) return {x, 1.0};
  if (x >= x2) return {1.0, 0.0};
  const double root = std::sqrt(eps_s * eps_s - (x - x2) * (x - x2));
  return {(1.0 - eps_s) + root, -(x - x2) / root};
}

namespace {

// sigma(d; d1, d2) / ((1 + eps) d - r s(d / r)), the shared form of V_m (r = 2 r_s) and V_t (r = r_s).
Jet barrier(double d, double r, double d2, double eps, double eps_s) {
  const Jet step = cubic_step(d, r, d2);
  if (step.value == 0.0) return {0.0, 0.0};
  const Jet sat = smooth_saturation(d / r, eps_s);
  const double g = (1.0 + eps) * d - r * sat.value;
  const double g_slope = (1.0 + eps) - sat.slope;
  return {step.value / g, step.slope / g - step.value * g_slope / (g * g)};
}

}  // namespace

Jet avoidance_barrier(double d, double safety_radius, double avoidance_radius, double eps_m,
                      double eps_s) {
  return barrier(d, 2.0 * safety_radius, avoidance_radius + safety_radius, eps_m, eps_s);
}

Jet keeping_barrier(double d_t, double safety_radius, double avoidance_radius, double eps_t,
                    double eps_s) {
  return barrier(d_t, safety_radius, avoidance_radius, eps_t, eps_s);
}

}  // namespace tubeswarm
