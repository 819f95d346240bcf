#include "tube/tube.hpp"

#include <algorithm>
#include <cmath>

namespace tubeswarm {

namespace {

constexpr double kTableStep = 0.05;           // [m] spacing of the tube's precomputed tables
constexpr double kProjectionTolerance = 1e-11;  // [m] Newton stops when its step is smaller
constexpr int kProjectionIterations = 40;
constexpr double kMaxNewtonStep = 1.0;        // [m] a Newton step longer than this is clipped
constexpr double kMinJacobian = 1e-9;         // 1 - kappa lambda below this: Newton gives up
constexpr double kContainsTolerance = 1e-9;   // [m] slack of contains() on the walls
constexpr int kProjectionBisections = 60;
constexpr double kNarrowStep = 0.01;          // [m] l spacing when scanning for narrow sections

}  // namespace

Tube::Tube(Curve curve, WidthProfile upper, WidthProfile lower)
    : curve_(std::move(curve)), upper_(std::move(upper)), lower_(std::move(lower)) {
  const int n = std::max(1, static_cast<int>(std::ceil(length() / kTableStep)));
  table_step_ = length() / n;
  flow_table_.assign(n + 1, 0.0);
  for (int k = 0; k <= n; ++k) {
    const double l = k * table_step_;
    const CurveFrame f = curve_.frame(l);
    sample_point_.push_back(f.point);
    sample_tangent_.push_back(f.tangent);
    if (k == n) break;
    const double a = l, b = l + table_step_;
    flow_table_[k + 1] = flow_table_[k] + gauss5([&](double s) {
                           const double r = r_c(s).value;
                           return 2.0 * r * r;
                         }, a, b);
    area_ += gauss5([&](double s) { return r_u(s).value + r_d(s).value; }, a, b);
  }
}

double Tube::clamp_l(double l) const {
  return closed() ? curve_.wrap(l) : std::clamp(l, 0.0, length());
}

Jet Tube::r_c(double l) const {
  const Jet u = r_u(l), d = r_d(l);
  return {0.5 * (u.value + d.value), 0.5 * (u.slope + d.slope)};
}

Vec2 Tube::upper_wall(double l) const {
  const CurveFrame f = frame(l);
  return f.point + r_u(l).value * f.normal;
}

Tube::SectionEnds Tube::section_ends(double l) const {
  const CurveFrame f = frame(l);
  return {f.point - r_d(l).value * f.normal, f.point + r_u(l).value * f.normal};
}

Vec2 Tube::lower_wall(double l) const {
  const CurveFrame f = frame(l);
  return f.point - r_d(l).value * f.normal;
}

bool Tube::contains(const Curvilinear& q) const {
  if (!closed() && (q.l < 0.0 || q.l > length())) return false;
  return q.lambda <= r_u(q.l).value + kContainsTolerance &&
         q.lambda >= -r_d(q.l).value - kContainsTolerance;
}

std::optional<TubeLocation> Tube::newton(const Vec2& p, double l) const {
  // Solve f(l) = (p - gamma(l)) . t_c(l) = 0; f'(l) = -(1 - kappa lambda).
  for (int it = 0; it < kProjectionIterations; ++it) {
    l = curve_.wrap(l);
    const CurveFrame f = frame(l);
    const Vec2 d = p - f.point;
    const double lambda = d.dot(f.normal);
    const double jacobian = 1.0 - f.curvature * lambda;
    if (jacobian < kMinJacobian) return std::nullopt;
    const double step = std::clamp(d.dot(f.tangent) / jacobian, -kMaxNewtonStep, kMaxNewtonStep);
    // Converged: take the last tiny step; the frame at hand is within kProjectionTolerance of it.
    if (std::abs(step) < kProjectionTolerance) return TubeLocation{{curve_.wrap(l + step), lambda}, f};
    l += step;
  }
  return std::nullopt;
}

TubeLocation Tube::locate(const Vec2& p, double l_guess) const {
  if (const auto loc = newton(p, l_guess); loc && contains(loc->q)) return *loc;
  return locate(p);
}

TubeLocation Tube::locate(const Vec2& p) const {
  // Candidates: sample cells where f(l) = (p - gamma(l)) . t_c(l) falls through zero, refined by
  // bisection. In a regular tube at most one of them has p inside its cross-section.
  const size_t n = sample_point_.size();
  auto f_sample = [&](size_t k) { return (p - sample_point_[k]).dot(sample_tangent_[k]); };
  auto f_at = [&](double l) {
    const CurveFrame fr = frame(l);
    return (p - fr.point).dot(fr.tangent);
  };
  std::optional<TubeLocation> best_inside, best_any;
  double best_excess = INFINITY;
  auto consider = [&](double l) {
    l = curve_.wrap(l);
    const CurveFrame fr = frame(l);
    const Curvilinear q{l, (p - fr.point).dot(fr.normal)};
    if (contains(q) && (!best_inside || std::abs(q.lambda) < std::abs(best_inside->q.lambda)))
      best_inside = TubeLocation{q, fr};
    // How far outside its cross-section the point is: picks the nearest wall for outside points.
    const double excess = std::max({q.lambda - r_u(l).value, -r_d(l).value - q.lambda, 0.0}) +
                          (closed() ? 0.0 : std::max({-l, l - length(), 0.0}));
    if (excess < best_excess) {
      best_excess = excess;
      best_any = TubeLocation{q, fr};
    }
  };
  const size_t cells = n - 1;
  double fa = f_sample(0);
  if (!closed() && fa < 0.0) consider(fa);  // before the entrance, on the straight extension
  for (size_t k = 0; k < cells; ++k) {
    const double fb = f_sample(k + 1);
    if (fa >= 0.0 && fb < 0.0) {
      double a = k * table_step_, b = (k + 1) * table_step_;
      for (int it = 0; it < kProjectionBisections && b - a > kProjectionTolerance; ++it) {
        const double m = 0.5 * (a + b);
        (f_at(m) >= 0.0 ? a : b) = m;
      }
      const double l0 = 0.5 * (a + b);
      const auto q = newton(p, l0);
      consider(q ? q->q.l : l0);
    }
    fa = fb;
  }
  if (!closed() && fa > 0.0) consider(length() + fa);  // beyond the exit
  if (best_inside) return *best_inside;
  if (best_any) return *best_any;
  const CurveFrame start = frame(0.0);
  return TubeLocation{{0.0, (p - start.point).dot(start.normal)}, start};
}

double Tube::primitive(double l) const {
  const size_t k = std::min(static_cast<size_t>(l / table_step_), flow_table_.size() - 2);
  return flow_table_[k] + gauss5([&](double s) {
           const double r = r_c(s).value;
           return 2.0 * r * r;
         }, k * table_step_, l);
}

double Tube::flow_integral(double a, double b) const {
  if (!closed()) return primitive(std::clamp(b, 0.0, length())) - primitive(std::clamp(a, 0.0, length()));
  // On a loop: whole turns plus the wrapped remainder.
  const double total = flow_table_.back();
  const double turns_a = std::floor(a / length()), turns_b = std::floor(b / length());
  return (turns_b - turns_a) * total + primitive(b - turns_b * length()) - primitive(a - turns_a * length());
}

std::vector<double> Tube::samples(double step) const {
  const int n = std::max(1, static_cast<int>(std::ceil(length() / step)));
  std::vector<double> l(n + 1);
  for (int k = 0; k <= n; ++k) l[k] = length() * k / n;
  return l;
}

std::vector<NarrowSection> Tube::narrow_sections(double safety_radius) const {
  std::vector<NarrowSection> out;
  std::optional<NarrowSection> open;
  for (double l : samples(kNarrowStep)) {
    const double r = r_c(l).value;
    const bool narrow = r > safety_radius && r <= 2.0 * safety_radius;
    if (narrow && !open) open = NarrowSection{l, l, r, l};
    if (narrow) {
      open->to = l;
      if (r < open->min_radius) {
        open->min_radius = r;
        open->at = l;
      }
    } else if (open) {
      out.push_back(*open);
      open.reset();
    }
  }
  if (open) out.push_back(*open);
  return out;
}

}  // namespace tubeswarm
