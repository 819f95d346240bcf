#include "tube/width.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tubeswarm {

WidthProfile WidthProfile::constant(double r) {
  WidthProfile w;
  w.kind_ = Kind::Constant;
  w.r_ = {r};
  return w;
}

WidthProfile WidthProfile::piecewise(std::vector<double> at, std::vector<double> r) {
  WidthProfile w;
  w.kind_ = Kind::Piecewise;
  // r = r1 + (r0 - r1) sigma(l; l0, l1) in each cell, the paper's smooth transition between two widths,
  // expanded once into the monomial coefficients of the cubic step (model.md section 5).
  for (size_t k = 0; k + 1 < at.size(); ++k) {
    const double d1 = at[k], d2 = at[k + 1], q = (d1 - d2) * (d1 - d2) * (d1 - d2), jump = r[k] - r[k + 1];
    w.step_.push_back({jump * -2.0 / q, jump * 3.0 * (d1 + d2) / q, jump * -6.0 * d1 * d2 / q,
                       r[k + 1] + jump * d2 * d2 * (3.0 * d1 - d2) / q});
  }
  w.at_ = std::move(at);
  w.r_ = std::move(r);
  return w;
}

WidthProfile WidthProfile::table(std::vector<double> at, std::vector<double> r) {
  WidthProfile w;
  w.kind_ = Kind::Hermite;
  const size_t n = at.size();
  std::vector<double> h(n - 1), delta(n - 1);
  for (size_t k = 0; k + 1 < n; ++k) {
    h[k] = at[k + 1] - at[k];
    delta[k] = (r[k + 1] - r[k]) / h[k];
  }
  std::vector<double> d(n, n == 2 ? delta[0] : 0.0);
  if (n > 2) {
    for (size_t k = 1; k + 1 < n; ++k) {
      if (delta[k - 1] * delta[k] > 0.0) {
        const double w1 = 2.0 * h[k] + h[k - 1], w2 = h[k] + 2.0 * h[k - 1];
        d[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
      }
    }
    // Shape-preserving three-point ends.
    auto end_slope = [](double h0, double h1, double d0, double d1) {
      double s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
      if (s * d0 <= 0.0) return 0.0;
      if (d0 * d1 < 0.0 && std::abs(s) > std::abs(3.0 * d0)) return 3.0 * d0;
      return s;
    };
    d[0] = end_slope(h[0], h[1], delta[0], delta[1]);
    d[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  }
  w.at_ = std::move(at);
  w.r_ = std::move(r);
  w.slope_ = std::move(d);
  return w;
}

WidthProfile WidthProfile::shaped(std::vector<double> at, std::vector<double> r, std::vector<WidthShape> shapes) {
  WidthProfile w;
  w.kind_ = Kind::Shaped;
  w.at_ = std::move(at);
  w.r_ = std::move(r);
  w.shapes_ = std::move(shapes);
  return w;
}

WidthProfile WidthProfile::sampled(double l0, double step, std::vector<double> r,
                                   std::vector<double> dr) {
  WidthProfile w;
  w.kind_ = Kind::Hermite;
  w.uniform_ = true;
  w.at_.resize(r.size());
  for (size_t k = 0; k < r.size(); ++k) w.at_[k] = l0 + step * static_cast<double>(k);
  w.r_ = std::move(r);
  w.slope_ = std::move(dr);
  return w;
}

Jet WidthProfile::at(double l) const {
  if (kind_ == Kind::Constant) return {r_[0], 0.0};
  if (l <= at_.front()) return {r_.front(), 0.0};
  if (l >= at_.back()) return {r_.back(), 0.0};
  size_t k;
  if (uniform_) {
    const double step = at_[1] - at_[0];
    k = std::min(static_cast<size_t>((l - at_[0]) / step), at_.size() - 2);
  } else {
    k = static_cast<size_t>(std::upper_bound(at_.begin(), at_.end(), l) - at_.begin()) - 1;
  }
  if (kind_ == Kind::Piecewise) {
    const auto& [a, b, c, d] = step_[k];
    return {((a * l + b) * l + c) * l + d, (3.0 * a * l + 2.0 * b) * l + c};
  }
  if (kind_ == Kind::Shaped) {
    const double h = at_[k + 1] - at_[k], t = (l - at_[k]) / h, jump = r_[k + 1] - r_[k];
    double s = 0.0, ds = 0.0;  // s(t) and ds/dt
    switch (shapes_[k]) {
      case WidthShape::Constant: break;
      case WidthShape::Linear: s = t, ds = 1.0; break;
      case WidthShape::Cosine:
        s = 0.5 * (1.0 - std::cos(std::numbers::pi * t)), ds = 0.5 * std::numbers::pi * std::sin(std::numbers::pi * t);
        break;
      case WidthShape::Smoothstep: s = t * t * (3.0 - 2.0 * t), ds = 6.0 * t * (1.0 - t); break;
      case WidthShape::Smootherstep:
        s = t * t * t * (t * (6.0 * t - 15.0) + 10.0), ds = 30.0 * t * t * (t - 1.0) * (t - 1.0);
        break;
    }
    return {r_[k] + jump * s, jump * ds / h};
  }
  const double l0 = at_[k], l1 = at_[k + 1], r0 = r_[k], r1 = r_[k + 1];
  const double h = l1 - l0, u = (l - l0) / h;
  const double m0 = slope_[k] * h, m1 = slope_[k + 1] * h;
  const double u2 = u * u, u3 = u2 * u;
  const double value = (2 * u3 - 3 * u2 + 1) * r0 + (u3 - 2 * u2 + u) * m0 +
                       (-2 * u3 + 3 * u2) * r1 + (u3 - u2) * m1;
  const double slope = ((6 * u2 - 6 * u) * r0 + (3 * u2 - 4 * u + 1) * m0 +
                        (-6 * u2 + 6 * u) * r1 + (3 * u2 - 2 * u) * m1) / h;
  return {value, slope};
}

}  // namespace tubeswarm
