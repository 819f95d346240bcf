#include "density.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tubeswarm {

namespace {

constexpr double kMinNormaliser = 1e-12;  // [m^3] A below this: R_O has no extent, rho_d is undefined
// Quadrature of the L2 error: cells of two bandwidths with 4 Gauss-Legendre points per direction; the
// 4-point rule's error term, f^(8) w^9 (4!)^4 / (9 (8!)^3), is about 3e-5 of a Gaussian of width h there.
constexpr double kBandwidthsPerCell = 2.0;
constexpr int kGaussPoints = 4;
constexpr double kGaussNodes[kGaussPoints] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                              0.8611363115940526};
constexpr double kGaussWeights[kGaussPoints] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                                0.3478548451374538};

}  // namespace

bool OccupiedRegion::contains(const Tube& tube, double l) const {
  if (!tube.closed()) return l >= l_b && l <= l_f;
  const double offset = tube.curve().wrap(l - l_b);
  return offset <= l_f - l_b;
}

OccupiedRegion occupied_region(const Tube& tube, const std::vector<double>& l) {
  OccupiedRegion r;
  if (l.empty()) return r;
  if (!tube.closed()) {
    const auto [lo, hi] = std::minmax_element(l.begin(), l.end());
    r.l_b = *lo;
    r.l_f = *hi;
  } else {
    // The occupied arc is the loop minus its largest empty gap.
    std::vector<double> s(l);
    for (double& v : s) v = tube.curve().wrap(v);
    std::sort(s.begin(), s.end());
    double gap = s.front() + tube.length() - s.back();
    size_t after = 0;
    for (size_t k = 1; k < s.size(); ++k)
      if (s[k] - s[k - 1] > gap) {
        gap = s[k] - s[k - 1];
        after = k;
      }
    r.l_b = s[after];
    r.l_f = r.l_b + (tube.length() - gap);
  }
  r.A = tube.flow_integral(r.l_b, r.l_f);
  return r;
}

namespace {

// Kernels of robots farther than this many bandwidths are left out of the L2 error's quadrature: each
// weighs at most exp(-kErrorCutoff^2 / 2) = 1.5e-8 of a kernel's peak.
constexpr double kErrorCutoff = 6.0;

// rho_hat(p) alone, without the gradient: the inner loop of the L2 error.
double kernel_density_value(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots, const Vec2& p, double h) {
  const double inv_2h2 = 1.0 / (2.0 * h * h), cutoff2 = kErrorCutoff * kErrorCutoff * h * h;
  double sum = 0.0;
  for (int j : robots) {
    const double d2 = (p - pos.col(j)).squaredNorm();
    if (d2 < cutoff2) sum += std::exp(-d2 * inv_2h2);
  }
  return sum / (2.0 * std::numbers::pi * static_cast<double>(robots.size()) * h * h);
}

}  // namespace

DensitySample kernel_density(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots,
                             const Vec2& p, double h) {
  DensitySample out;
  if (robots.empty()) return out;
  const double inv_2h2 = 1.0 / (2.0 * h * h);
  double sum = 0.0;
  Vec2 grad = Vec2::Zero();
  for (int j : robots) {
    const Vec2 d = p - pos.col(j);
    const double w = std::exp(-d.squaredNorm() * inv_2h2);
    sum += w;
    grad -= w * d;
  }
  const double norm = 1.0 / (2.0 * std::numbers::pi * static_cast<double>(robots.size()) * h * h);
  out.rho = norm * sum;
  out.grad = norm * grad / (h * h);
  return out;
}

void kernel_density_at_robots(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots, double h,
                              std::vector<double>& rho, Eigen::Matrix2Xd& grad) {
  const double inv_2h2 = 1.0 / (2.0 * h * h);
  for (int i : robots) {
    rho[i] = 1.0;  // the robot's own kernel, exp(0)
    grad.col(i).setZero();
  }
  for (size_t a = 0; a < robots.size(); ++a) {
    const int i = robots[a];
    for (size_t b = a + 1; b < robots.size(); ++b) {
      const int j = robots[b];
      const Vec2 d = pos.col(i) - pos.col(j);
      const double w = std::exp(-d.squaredNorm() * inv_2h2);
      rho[i] += w;
      rho[j] += w;
      grad.col(i) -= w * d;
      grad.col(j) += w * d;
    }
  }
  const double norm = 1.0 / (2.0 * std::numbers::pi * static_cast<double>(robots.size()) * h * h);
  for (int i : robots) {
    rho[i] *= norm;
    grad.col(i) *= norm / (h * h);
  }
}

DensitySample desired_density(const Tube& tube, const OccupiedRegion& region, const Curvilinear& q,
                              const CurveFrame& frame) {
  DensitySample out;
  if (region.A < kMinNormaliser || !region.contains(tube, q.l)) return out;
  const Jet rc = tube.r_c(q.l);
  out.rho = rc.value / region.A;
  out.grad = (rc.slope / region.A) * Tube::grad_l(frame, q.lambda);
  return out;
}

double density_l2_error(const Tube& tube, const OccupiedRegion& region, const Eigen::Matrix2Xd& pos,
                        const std::vector<int>& robots, double h) {
  const double span = region.l_f - region.l_b;
  if (robots.empty() || region.A < kMinNormaliser) return 0.0;
  const double cell = h * kBandwidthsPerCell;
  const int nl = std::max(1, static_cast<int>(std::ceil(span / cell)));
  const double dl = span / nl;
  double sum = 0.0;
  for (int a = 0; a < nl; ++a) {
    for (int ga = 0; ga < kGaussPoints; ++ga) {
      const double l = region.l_b + dl * (a + 0.5 + 0.5 * kGaussNodes[ga]);
      const double wl = 0.5 * dl * kGaussWeights[ga];
      const CurveFrame f = tube.frame(l);
      const double ru = tube.r_u(l).value, rd = tube.r_d(l).value;
      const double rho_d = tube.r_c(l).value / region.A;
      const int nm = std::max(1, static_cast<int>(std::ceil((ru + rd) / cell)));
      const double dm = (ru + rd) / nm;
      for (int b = 0; b < nm; ++b) {
        for (int gb = 0; gb < kGaussPoints; ++gb) {
          const double lambda = -rd + dm * (b + 0.5 + 0.5 * kGaussNodes[gb]);
          const double w = wl * 0.5 * dm * kGaussWeights[gb] * (1.0 - f.curvature * lambda);
          const Vec2 p = f.point + lambda * f.normal;
          const double e = kernel_density_value(pos, robots, p, h) - rho_d;
          sum += w * e * e;
        }
      }
    }
  }
  return std::sqrt(sum);
}

}  // namespace tubeswarm
