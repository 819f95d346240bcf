// Small 2-D helpers shared by the tube, the controller and the metrics.
#pragma once

#include <Eigen/Core>

namespace tubeswarm {

using Vec2 = Eigen::Vector2d;

// z-component of the 3-D cross product.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Rotation by +90 degrees (counter-clockwise): n_c from t_c (model.md section 1).
inline Vec2 rotate_ccw(const Vec2& v) { return {-v.y(), v.x()}; }

// Nodes and weights of 5-point Gauss-Legendre quadrature on [-1, 1].
inline constexpr double kGauss5Nodes[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                           0.5384693101056831, 0.9061798459386640};
inline constexpr double kGauss5Weights[5] = {0.2369268850561891, 0.4786286704993665,
                                             0.5688888888888889, 0.4786286704993665,
                                             0.2369268850561891};

// Integral of f over [a, b] by 5-point Gauss-Legendre (exact for degree 9).
template <class F>
double gauss5(F&& f, double a, double b) {
  const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
  double sum = 0.0;
  for (int k = 0; k < 5; ++k) sum += kGauss5Weights[k] * f(mid + half * kGauss5Nodes[k]);
  return half * sum;
}

}  // namespace tubeswarm
