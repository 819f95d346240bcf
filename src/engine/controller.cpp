#include "engine/controller.hpp"

#include <cmath>

#include "tube/barrier.hpp"

namespace tubeswarm {

namespace {
constexpr int kScaleSteps = 20;  // the reference's u4 scaling: c = 1, 0.95, ..., 0, in steps of 1/20
}  // namespace

Vec2 saturate(const Vec2& u, double v_max) {
  const double n = u.norm();
  return n <= v_max ? u : Vec2(v_max * u / n);
}

Vec2 u_line(const ControllerParams& c, const CurveFrame& frame) { return c.k1 * frame.tangent; }

Vec2 u_avoid_pair(const ControllerParams& c, const RobotParams& r, const Vec2& offset, double d) {
  const Jet vm = avoidance_barrier(d, r.safety_radius, r.avoidance_radius, c.eps_m, c.eps_s);
  return -c.k2 * vm.slope * offset / d;
}

Vec2 u_keep(const ControllerParams& c, const RobotParams& r, const Tube& tube, const CurveFrame& frame,
            const Curvilinear& q) {
  const bool upper = q.lambda >= 0.0;
  const double d_t = tube.wall_gap(q);
  const Jet vt = keeping_barrier(d_t, r.safety_radius, r.avoidance_radius, c.eps_t, c.eps_s);
  const Vec2 grad_dt = upper ? Vec2(-frame.normal) : Vec2(frame.normal);  // -sign(lambda) n_c
  return -c.k3 * vt.slope * grad_dt;
}

Vec2 u_keep_euclidean(const ControllerParams& c, const RobotParams& r, const Tube& tube, const Walls& walls,
                      const CurveFrame& frame, const Curvilinear& q, const Vec2& p) {
  if (tube.wall_gap(q) <= 0.0) return u_keep(c, r, tube, frame, q);
  Vec2 u = Vec2::Zero();
  for (const Walls::Side side : {Walls::Side::Upper, Walls::Side::Lower}) {
    const Walls::Nearest w = walls.nearest(p, side, r.avoidance_radius);  // V_t = 0 from r_a on
    if (!(w.distance > 0.0) || !std::isfinite(w.distance)) continue;
    const Jet vt = keeping_barrier(w.distance, r.safety_radius, r.avoidance_radius, c.eps_t, c.eps_s);
    u += -c.k3 * vt.slope * (p - w.point) / w.distance;  // grad d_w points from the wall to p
  }
  return u;
}

double u_density_scale(U4Scaling scaling, double u4_cap, double u123_norm, double u4_norm) {
  if (scaling == U4Scaling::Capped) return u4_norm <= u4_cap * u123_norm ? 1.0 : u4_cap * u123_norm / u4_norm;
  if (u4_norm <= u123_norm) return 1.0;
  if (scaling == U4Scaling::Exact) return u123_norm / u4_norm;
  for (int k = 0; k <= kScaleSteps; ++k) {
    // (20 - k) / 20 is correctly rounded and exactly 0 at the end; 1 - 0.05 k is -5.6e-17 there when a
    // compiler fuses it into one multiply-add (clang does).
    const double scale = static_cast<double>(kScaleSteps - k) / kScaleSteps;
    if (scale * u4_norm <= u123_norm) return scale;
  }
  return 0.0;
}

namespace {

// |v| without overflow: Eigen's norm() squares first, so |(1e154, 1e154)| would be inf and scale u4 to 0.
// The rescaled form only where the plain one overflows, so that ordinary results keep their bits.
double norm(const Vec2& v) {
  const double n = v.norm();
  if (std::isfinite(n) || !v.allFinite()) return n;
  const double m = v.cwiseAbs().maxCoeff();
  return m * (v / m).norm();
}

}  // namespace

Vec2 u_density(const ControllerParams& c, double rho_hat, const Vec2& grad_rho_hat,
               const Vec2& grad_rho_d, const Vec2& u123) {
  const Vec2 u4 = -c.k4 * (grad_rho_hat - grad_rho_d) / rho_hat;
  return u_density_scale(c.u4_scaling, c.u4_cap, norm(u123), norm(u4)) * u4;  // a non-finite u4 stays so
}

}  // namespace tubeswarm
