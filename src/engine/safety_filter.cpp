#include "engine/safety_filter.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace tubeswarm {

namespace {

// [m/s] a velocity this close to a half-plane's line meets it: the rounding of the line's own point.
constexpr double kOnLine = 1e-12;
// A command this little beyond the rim is on it: sat(u, v_max) rounds to within an ulp or two of v_max.
constexpr double kRimTolerance = 1e-12;
// Bisection steps of the relaxation rule: the common relaxation to 2^-60 of its bracket.
constexpr int kRelaxationSteps = 60;

Vec2 into_disc(const Vec2& u, const ReachDisc& reach) {
  const Vec2 w = u - reach.centre;
  const double n = w.norm();
  return n <= reach.radius * (1.0 + kRimTolerance) ? u : Vec2(reach.centre + w * (reach.radius / n));
}

// A bound no velocity of the disc can meet asks for what the disc can give along its normal, the most: so one
// hopeless condition (a robot seen deep inside the envelope) does not relax every other, the walls' included.
double capped_bound(const HalfPlane& h, const ReachDisc& reach) {
  return std::min(h.bound, h.normal.dot(reach.centre) + reach.radius);
}

// The incremental solve with every (capped) bound lowered by `relax`; nullopt when nothing is feasible.
std::optional<Vec2> solve(const Vec2& u, const ReachDisc& reach, std::span<const HalfPlane> planes, double relax) {
  Vec2 v = into_disc(u, reach);
  for (size_t k = 0; k < planes.size(); ++k) {
    const HalfPlane& hk = planes[k];
    const double bk = capped_bound(hk, reach) - relax;
    if (hk.normal.dot(v) >= bk - kOnLine) continue;
    // The optimum lies on the line normal . v = bk: v(t) = base + t dir.
    const Vec2 base = hk.normal * bk, dir = rotate_ccw(hk.normal);
    const Vec2 w = base - reach.centre;
    const double wd = w.dot(dir), q = wd * wd - (w.squaredNorm() - reach.radius * reach.radius);
    if (q < 0.0) return std::nullopt;  // the line misses the reach disc
    double lo = -wd - std::sqrt(q), hi = -wd + std::sqrt(q);
    for (size_t j = 0; j < k; ++j) {
      const double den = planes[j].normal.dot(dir);
      const double num = capped_bound(planes[j], reach) - relax - planes[j].normal.dot(base);
      if (den == 0.0) {
        if (num > kOnLine) return std::nullopt;  // parallel, and the line lies outside it
      } else if (den > 0.0) {
        lo = std::max(lo, num / den);
      } else {
        hi = std::min(hi, num / den);
      }
    }
    if (lo > hi) return std::nullopt;
    v = base + std::clamp((u - base).dot(dir), lo, hi) * dir;
  }
  return v;
}

}  // namespace

FilteredCommand nearest_safe_velocity(const Vec2& u, const ReachDisc& reach, std::span<const HalfPlane> planes) {
  FilteredCommand out;
  // Changed: against the command brought into the reach disc, which is the robot model's own limit.
  const Vec2 reachable = into_disc(u, reach);
  if (std::optional<Vec2> v = solve(u, reach, planes, 0.0)) {
    out.velocity = *v;
    out.changed = !(out.velocity.array() == reachable.array()).all();
    out.feasible = std::all_of(planes.begin(), planes.end(), [&](const HalfPlane& h) { return h.bound <= capped_bound(h, reach); });
    if (!out.feasible) out.changed = true;
    return out;
  }
  // The relaxation rule: at the disc's centre every bound lowered by its own shortfall is met, so the
  // largest shortfall is feasible; bisect down to the least common relaxation.
  double lo = 0.0, hi = 0.0;
  for (const HalfPlane& h : planes) hi = std::max(hi, capped_bound(h, reach) - h.normal.dot(reach.centre));
  for (int k = 0; k < kRelaxationSteps && hi - lo > 0.0; ++k) {
    const double mid = 0.5 * (lo + hi);
    (solve(u, reach, planes, mid) ? hi : lo) = mid;
  }
  const std::optional<Vec2> v = solve(u, reach, planes, hi);
  out.velocity = v ? *v : reach.centre;
  out.changed = true;
  out.feasible = false;
  out.relaxation = hi;
  return out;
}

double pair_share(double dl, double safety_radius) {
  // Linear in the order over one body's diameter: side by side half each, one behind the other kShareAhead
  // for the robot ahead (continuous, so that robots passing each other see no jump).
  const double ahead = std::clamp(dl / (2.0 * safety_radius), -1.0, 1.0);
  return 0.5 - (0.5 - kShareAhead) * ahead;
}

double seen_position_error(int latency_steps, double v_max, double dt, double position_noise) {
  return latency_steps * v_max * dt + kNoiseSigmas * std::sqrt(2.0) * position_noise;
}

double braking_distance(double closing_speed, double deceleration) {
  return closing_speed > 0.0 ? closing_speed * closing_speed / (2.0 * deceleration) : 0.0;
}

double yield_angle(double dl, double safety_radius) {
  return kYieldAngle * std::max(0.0, 1.0 - std::abs(dl) / (2.0 * safety_radius));
}

double barrier_reach(double v_bound, double dt, double gamma, double share) {
  return v_bound * dt / (share * gamma) * (1.0 + std::sin(kYieldAngle)) / std::cos(kYieldAngle);
}

HalfPlane pair_condition(const Vec2& offset, double d, double safety_radius, double share, double gamma, double dt,
                         double angle, double v_bound, double margin) {
  const double h = d - 2.0 * safety_radius - kFilterClearance - margin;
  const double bound = -share * gamma * h / dt;
  const Vec2 e = offset / d;
  if (angle == 0.0) return {e, bound};
  const double c = std::cos(angle), s = std::sin(angle);
  return {Vec2(c * e.x() - s * e.y(), s * e.x() + c * e.y()), (bound + v_bound * s) / c};
}

HalfPlane wall_condition(const Vec2& offset, double d, double safety_radius, double gamma, double dt, double margin) {
  const double h = d - safety_radius - kFilterClearance - margin;
  return {offset / d, -gamma * h / dt};
}

}  // namespace tubeswarm
