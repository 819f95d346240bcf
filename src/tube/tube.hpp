// The virtual tube: generating curve plus widths r_u(l), r_d(l), and its curvilinear coordinates
// <l, lambda> (model.md section 1).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tube/curve.hpp"
#include "tube/width.hpp"

namespace tubeswarm {

// Curvilinear coordinates of a point: its cross-section l and signed offset lambda along n_c(l).
struct Curvilinear {
  double l = 0.0;       // [m]
  double lambda = 0.0;  // [m]
};

// A point located in the tube: its curvilinear coordinates and the curve's frame at its l.
struct TubeLocation {
  Curvilinear q;
  CurveFrame frame;
};

// An interval of l whose cross-sections are narrow: r_s < sigma(l) = r_c(l) <= 2 r_s.
struct NarrowSection {
  double from = 0.0, to = 0.0;  // [m]
  double min_radius = 0.0;      // [m] smallest r_c inside
  double at = 0.0;              // [m] where that minimum is
};

class Tube {
 public:
  Tube() = default;
  Tube(Curve curve, WidthProfile upper, WidthProfile lower);

  const Curve& curve() const { return curve_; }
  double length() const { return curve_.length(); }
  bool closed() const { return curve_.closed(); }
  CurveFrame frame(double l) const { return curve_.frame(l); }

  // Widths at l with their l-derivatives; beyond an open tube's ends the end widths continue.
  Jet r_u(double l) const { return upper_.at(clamp_l(l)); }
  Jet r_d(double l) const { return lower_.at(clamp_l(l)); }
  Jet r_c(double l) const;  // (r_u + r_d) / 2, the flow capacity sigma(l)
  Vec2 upper_wall(double l) const;  // p_u(l)
  Vec2 lower_wall(double l) const;  // p_d(l)
  // Both ends of the cross-section C(l), p_d(l) and p_u(l), from one frame (the same values as above).
  struct SectionEnds {
    Vec2 lower, upper;
  };
  SectionEnds section_ends(double l) const;

  // Curvilinear coordinates of p: Newton from l_guess (warm start), with a global search as fallback.
  TubeLocation locate(const Vec2& p, double l_guess) const;
  // Curvilinear coordinates of p by a global search over the whole curve.
  TubeLocation locate(const Vec2& p) const;
  Curvilinear project(const Vec2& p, double l_guess) const { return locate(p, l_guess).q; }
  Curvilinear project(const Vec2& p) const { return locate(p).q; }
  // grad l(p) = t_c(l_p) / (1 - kappa(l_p) lambda_p), from the frame at l_p.
  static Vec2 grad_l(const CurveFrame& frame, double lambda) {
    return frame.tangent / (1.0 - frame.curvature * lambda);
  }
  Vec2 grad_l(const Curvilinear& q) const { return grad_l(frame(q.l), q.lambda); }
  // d_t: distance from <l, lambda> to the wall on its side, along the cross-section C(l).
  double wall_gap(const Curvilinear& q) const {
    return q.lambda >= 0.0 ? r_u(q.l).value - q.lambda : r_d(q.l).value + q.lambda;
  }
  // Is <l, lambda> inside the tube (0 <= l <= L on an open tube, -r_d <= lambda <= r_u)?
  bool contains(const Curvilinear& q) const;

  double area() const { return area_; }  // S = integral of (r_d + r_u) dl [m^2]
  // Integral of 2 r_c(l)^2 over [a, b] (a <= b; a loop wraps): the normaliser A of rho_d.
  double flow_integral(double a, double b) const;
  std::vector<NarrowSection> narrow_sections(double safety_radius) const;

  // Uniform samples of l in [0, L] (for tables, checks and wall polylines).
  std::vector<double> samples(double step) const;

 private:
  double clamp_l(double l) const;
  double primitive(double l) const;  // integral of 2 r_c^2 from 0 to l, l in [0, L]
  std::optional<TubeLocation> newton(const Vec2& p, double l) const;

  Curve curve_;
  WidthProfile upper_, lower_;
  double area_ = 0.0;
  double table_step_ = 0.0;
  std::vector<double> flow_table_;     // primitive at k * table_step_
  std::vector<Vec2> sample_point_;     // curve samples at k * table_step_ (global projection)
  std::vector<Vec2> sample_tangent_;
};

}  // namespace tubeswarm
