// The generating curve gamma(l) of the tube, parametrised by arc length l in [0, L] (model.md section 1).
#pragma once

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "base/geometry.hpp"

namespace tubeswarm {

// Point, unit tangent t_c, unit normal n_c (t_c turned +90 degrees) and signed curvature at one l.
struct CurveFrame {
  Vec2 point;
  Vec2 tangent;
  Vec2 normal;
  double curvature;  // [1/m], positive when the curve turns towards n_c
};

// One C^2 piece of the curve: a line segment, a circular arc, or a cubic polynomial in u in [0, 1].
class CurvePiece {
 public:
  static CurvePiece line(const Vec2& from, const Vec2& to);
  // Arc around `center` from angle theta0 [rad] through the signed sweep [rad] (positive: CCW).
  static CurvePiece arc(const Vec2& center, double radius, double theta0, double sweep);
  // Hermite cubic from p0 to p1 with derivatives m0, m1 with respect to u.
  static CurvePiece hermite(const Vec2& p0, const Vec2& m0, const Vec2& p1, const Vec2& m1);

  double length() const { return length_; }
  // Frame at arc length s in [0, length()] from the piece's start.
  CurveFrame frame(double s) const;
  // A box holding every point of the piece: the segment's, the whole circle's for an arc, the control
  // polygon's for a cubic (a Bezier curve lies in the hull of its control points).
  std::pair<Vec2, Vec2> bounds() const;

 private:
  enum class Kind { Line, Arc, Cubic };
  CurvePiece() = default;
  void tabulate_arc_length();
  Vec2 d1(double u) const;  // dp/du
  Vec2 d2(double u) const;  // d^2p/du^2
  double u_at(double s) const;

  Kind kind_ = Kind::Line;
  std::array<Vec2, 4> c_{};  // Line: c0 + u c1; Cubic: c0 + c1 u + c2 u^2 + c3 u^3; Arc: c0 = centre
  double radius_ = 0.0, theta0_ = 0.0, sweep_ = 0.0;  // Arc only
  double length_ = 0.0;                               // [m]
  std::vector<double> table_s_;                       // Cubic: arc length at u = k / (size - 1)
  std::vector<double> table_speed_;                   // Cubic: |dp/du| at the same u
};

class Curve {
 public:
  Curve() = default;
  Curve(std::vector<CurvePiece> pieces, bool closed);

  double length() const { return length_; }
  bool closed() const { return closed_; }
  // Frame at l. A loop wraps l; an open curve continues straight beyond its two ends.
  CurveFrame frame(double l) const;
  Vec2 point(double l) const { return frame(l).point; }
  // l wrapped into [0, L) on a loop; unchanged on an open curve.
  double wrap(double l) const;
  // Smallest l at which the curve's x (axis 0) or y (axis 1) first equals `value`, if it ever does.
  std::optional<double> first_crossing(int axis, double value) const;

 private:
  std::vector<CurvePiece> pieces_;
  std::vector<double> starts_;  // [m] arc length at the start of each piece
  double length_ = 0.0;         // [m]
  bool closed_ = false;
};

// Pieces of the cubic spline y(x) through `points` (x strictly increasing); each end is clamped to the
// given slope dy/dx, or natural when none is given.
std::vector<CurvePiece> spline_y_of_x(const std::vector<Vec2>& points,
                                      std::optional<double> slope_start, std::optional<double> slope_end);
// Pieces of a parametric cubic spline through `points` with chord-length knots; each end is clamped to
// the given unit direction, or natural when none is given.
std::vector<CurvePiece> spline_parametric(const std::vector<Vec2>& points,
                                          std::optional<Vec2> tangent_start,
                                          std::optional<Vec2> tangent_end);

}  // namespace tubeswarm
