#include "tube/curve.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace tubeswarm {

namespace {

constexpr int kArcLengthCells = 128;         // cells of a cubic piece's arc-length table
constexpr int kNewtonIterations = 30;        // cap on Newton steps inverting s(u)
constexpr double kArcLengthTolerance = 1e-12;  // [m] relative to the piece length
constexpr double kCrossingStep = 0.01;       // [m] sampling step when searching a coordinate crossing
constexpr int kCrossingBisections = 60;

}  // namespace

CurvePiece CurvePiece::line(const Vec2& from, const Vec2& to) {
  CurvePiece p;
  p.kind_ = Kind::Line;
  p.c_[0] = from;
  p.c_[1] = to - from;
  p.length_ = p.c_[1].norm();
  return p;
}

CurvePiece CurvePiece::arc(const Vec2& center, double radius, double theta0, double sweep) {
  CurvePiece p;
  p.kind_ = Kind::Arc;
  p.c_[0] = center;
  p.radius_ = radius;
  p.theta0_ = theta0;
  p.sweep_ = sweep;
  p.length_ = radius * std::abs(sweep);
  return p;
}

CurvePiece CurvePiece::hermite(const Vec2& p0, const Vec2& m0, const Vec2& p1, const Vec2& m1) {
  CurvePiece p;
  p.kind_ = Kind::Cubic;
  p.c_[0] = p0;
  p.c_[1] = m0;
  p.c_[2] = -3.0 * p0 - 2.0 * m0 + 3.0 * p1 - m1;
  p.c_[3] = 2.0 * p0 + m0 - 2.0 * p1 + m1;
  p.tabulate_arc_length();
  return p;
}

Vec2 CurvePiece::d1(double u) const { return c_[1] + (2.0 * c_[2] + 3.0 * c_[3] * u) * u; }
Vec2 CurvePiece::d2(double u) const { return 2.0 * c_[2] + 6.0 * c_[3] * u; }

void CurvePiece::tabulate_arc_length() {
  table_s_.assign(kArcLengthCells + 1, 0.0);
  table_speed_.resize(kArcLengthCells + 1);
  const double du = 1.0 / kArcLengthCells;
  for (int k = 0; k <= kArcLengthCells; ++k) table_speed_[k] = d1(k * du).norm();
  for (int k = 0; k < kArcLengthCells; ++k)
    table_s_[k + 1] =
        table_s_[k] + gauss5([&](double u) { return d1(u).norm(); }, k * du, (k + 1) * du);
  length_ = table_s_.back();
}

double CurvePiece::u_at(double s) const {
  // Cell holding s; a cubic Hermite guess of u(s) from du/ds = 1/|p'(u)| at the cell's ends; then Newton
  // on s(u) = s with ds/du = |p'(u)| (each step squares the error of the already close guess).
  const double du = 1.0 / kArcLengthCells;
  // The last cell whose start is at most s (the first if none is), found from the cell s would be in at
  // uniform speed: the speed varies little along a piece, so a step or two at most.
  const double guess = s / length_ * kArcLengthCells;
  int k = guess > 0.0 ? static_cast<int>(std::min(guess, kArcLengthCells - 1.0)) : 0;
  while (k > 0 && table_s_[k] > s) --k;
  while (k < kArcLengthCells - 1 && table_s_[k + 1] <= s) ++k;
  const double u0 = k * du, s0 = table_s_[k], h = table_s_[k + 1] - s0;
  if (h <= 0.0) return u0;
  const double t = std::clamp((s - s0) / h, 0.0, 1.0);
  const double m0 = h / table_speed_[k], m1 = h / table_speed_[k + 1];  // du/dt at the cell's ends
  const double t2 = t * t, t3 = t2 * t;
  double u = u0 + (t3 - 2.0 * t2 + t) * m0 + (-2.0 * t3 + 3.0 * t2) * du + (t3 - t2) * m1;
  for (int iteration = 0; iteration < kNewtonIterations; ++iteration) {
    const double residual = s0 + gauss5([&](double v) { return d1(v).norm(); }, u0, u) - s;
    if (std::abs(residual) <= kArcLengthTolerance * std::max(1.0, length_)) break;
    u = std::clamp(u - residual / d1(u).norm(), u0, u0 + du);
  }
  return u;
}

std::pair<Vec2, Vec2> CurvePiece::bounds() const {
  switch (kind_) {
    case Kind::Line:
      return {c_[0].cwiseMin(c_[0] + c_[1]), c_[0].cwiseMax(c_[0] + c_[1])};
    case Kind::Arc:
      return {c_[0] - Vec2(radius_, radius_), c_[0] + Vec2(radius_, radius_)};
    case Kind::Cubic: {
      // The power basis' control points: P0 = c0, P1 = c0 + c1/3, P2 = c0 + 2 c1/3 + c2/3, P3 = c0 + c1 + c2 + c3.
      const std::array<Vec2, 4> control = {c_[0], c_[0] + c_[1] / 3.0, c_[0] + (2.0 * c_[1] + c_[2]) / 3.0,
                                           c_[0] + c_[1] + c_[2] + c_[3]};
      Vec2 lo = control[0], hi = control[0];
      for (const Vec2& q : control) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      return {lo, hi};
    }
  }
  return {c_[0], c_[0]};
}

CurveFrame CurvePiece::frame(double s) const {
  CurveFrame f{};
  switch (kind_) {
    case Kind::Line:
      f.tangent = c_[1] / length_;
      f.point = c_[0] + s * f.tangent;
      f.curvature = 0.0;
      break;
    case Kind::Arc: {
      const double turn = sweep_ > 0.0 ? 1.0 : -1.0;
      const double theta = theta0_ + turn * s / radius_;
      const Vec2 radial(std::cos(theta), std::sin(theta));
      f.point = c_[0] + radius_ * radial;
      f.tangent = turn * rotate_ccw(radial);
      f.curvature = turn / radius_;
      break;
    }
    case Kind::Cubic: {
      const double u = u_at(s);
      const Vec2 v = d1(u), a = d2(u);
      const double speed = v.norm();
      f.point = c_[0] + (c_[1] + (c_[2] + c_[3] * u) * u) * u;
      f.tangent = v / speed;
      f.curvature = cross(v, a) / (speed * speed * speed);
      break;
    }
  }
  f.normal = rotate_ccw(f.tangent);
  return f;
}

Curve::Curve(std::vector<CurvePiece> pieces, bool closed)
    : pieces_(std::move(pieces)), closed_(closed) {
  assert(!pieces_.empty());
  starts_.reserve(pieces_.size());
  for (const CurvePiece& p : pieces_) {
    starts_.push_back(length_);
    length_ += p.length();
  }
}

double Curve::wrap(double l) const {
  if (!closed_) return l;
  l = std::fmod(l, length_);
  return l < 0.0 ? l + length_ : l;
}

CurveFrame Curve::frame(double l) const {
  l = wrap(l);
  if (!closed_ && (l < 0.0 || l > length_)) {
    // Straight continuation past an end (the paper's extended tube of Remark 1).
    CurveFrame end = l < 0.0 ? pieces_.front().frame(0.0) : pieces_.back().frame(pieces_.back().length());
    end.point += (l < 0.0 ? l : l - length_) * end.tangent;
    end.curvature = 0.0;
    return end;
  }
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), l);
  const size_t i = static_cast<size_t>(std::max<std::ptrdiff_t>(0, it - starts_.begin() - 1));
  return pieces_[i].frame(std::clamp(l - starts_[i], 0.0, pieces_[i].length()));
}

std::optional<double> Curve::first_crossing(int axis, double value) const {
  const int n = std::max(1, static_cast<int>(std::ceil(length_ / kCrossingStep)));
  const double step = length_ / n;
  // Pieces wholly on one side of `value` (by their boxes, with room for rounding): no sample inside one
  // changes sign, so none is evaluated there. Only signs decide the scan and the bisection, so the bracket
  // found, and the result, are the plain scan's, bit for bit.
  std::vector<int> side(pieces_.size());  // -1 below, +1 above, 0 may cross
  for (size_t i = 0; i < pieces_.size(); ++i) {
    const auto [lo, hi] = pieces_[i].bounds();
    const double margin = 1e-9 * (1.0 + std::abs(lo[axis]) + std::abs(hi[axis]) + std::abs(value));
    side[i] = hi[axis] < value - margin ? -1 : lo[axis] > value + margin ? 1 : 0;
  }
  double a = 0.0, fa = point(0.0)[axis] - value;
  if (fa == 0.0) return 0.0;
  size_t piece = 0;
  for (int k = 1; k <= n; ++k) {
    double b = k * step;
    while (piece + 1 < pieces_.size() && starts_[piece + 1] <= b) ++piece;
    const double end = piece + 1 < pieces_.size() ? starts_[piece + 1] : length_;
    if (b > starts_[piece] && b < end && side[piece] != 0 && (fa < 0.0) == (side[piece] < 0)) {
      a = b;  // fb has fa's sign
      continue;
    }
    const double fb = point(b)[axis] - value;
    if (fb == 0.0) return b;
    if ((fa < 0.0) != (fb < 0.0)) {
      for (int it = 0; it < kCrossingBisections; ++it) {
        const double m = 0.5 * (a + b), fm = point(m)[axis] - value;
        if ((fa < 0.0) == (fm < 0.0)) {
          a = m;
          fa = fm;
        } else {
          b = m;
        }
      }
      return 0.5 * (a + b);
    }
    a = b;
    fa = fb;
  }
  return std::nullopt;
}

namespace {

// Derivatives s_k at the knots of a C^2 cubic spline through (t_k, y_k); each end is clamped to the given
// derivative or natural (zero second derivative). Tridiagonal system solved by the Thomas algorithm.
std::vector<double> spline_slopes(const std::vector<double>& t, const std::vector<double>& y,
                                  std::optional<double> start, std::optional<double> end) {
  const size_t n = t.size();
  std::vector<double> lower(n, 0.0), diag(n, 1.0), upper(n, 0.0), rhs(n, 0.0);
  auto h = [&](size_t k) { return t[k + 1] - t[k]; };
  auto delta = [&](size_t k) { return (y[k + 1] - y[k]) / h(k); };
  if (start) {
    rhs[0] = *start;
  } else {
    diag[0] = 2.0;
    upper[0] = 1.0;
    rhs[0] = 3.0 * delta(0);
  }
  for (size_t k = 1; k + 1 < n; ++k) {
    lower[k] = h(k);
    diag[k] = 2.0 * (h(k - 1) + h(k));
    upper[k] = h(k - 1);
    rhs[k] = 3.0 * (h(k) * delta(k - 1) + h(k - 1) * delta(k));
  }
  if (end) {
    rhs[n - 1] = *end;
  } else {
    lower[n - 1] = 1.0;
    diag[n - 1] = 2.0;
    rhs[n - 1] = 3.0 * delta(n - 2);
  }
  for (size_t k = 1; k < n; ++k) {
    const double m = lower[k] / diag[k - 1];
    diag[k] -= m * upper[k - 1];
    rhs[k] -= m * rhs[k - 1];
  }
  std::vector<double> s(n);
  s[n - 1] = rhs[n - 1] / diag[n - 1];
  for (size_t k = n - 1; k-- > 0;) s[k] = (rhs[k] - upper[k] * s[k + 1]) / diag[k];
  return s;
}

}  // namespace

std::vector<CurvePiece> spline_y_of_x(const std::vector<Vec2>& points,
                                      std::optional<double> slope_start, std::optional<double> slope_end) {
  std::vector<double> x, y;
  for (const Vec2& p : points) {
    x.push_back(p.x());
    y.push_back(p.y());
  }
  const std::vector<double> s = spline_slopes(x, y, slope_start, slope_end);
  std::vector<CurvePiece> pieces;
  for (size_t k = 0; k + 1 < points.size(); ++k) {
    const double h = x[k + 1] - x[k];
    pieces.push_back(CurvePiece::hermite(points[k], Vec2(h, h * s[k]), points[k + 1],
                                         Vec2(h, h * s[k + 1])));
  }
  return pieces;
}

std::vector<CurvePiece> spline_parametric(const std::vector<Vec2>& points,
                                          std::optional<Vec2> tangent_start,
                                          std::optional<Vec2> tangent_end) {
  std::vector<double> t{0.0}, x, y;
  for (size_t k = 0; k < points.size(); ++k) {
    x.push_back(points[k].x());
    y.push_back(points[k].y());
    if (k > 0) t.push_back(t.back() + (points[k] - points[k - 1]).norm());
  }
  // With chord-length knots |gamma'| is close to 1, so a unit direction is the clamped derivative.
  auto component = [](const std::optional<Vec2>& v, int i) {
    return v ? std::optional<double>((*v)[i]) : std::nullopt;
  };
  const std::vector<double> sx = spline_slopes(t, x, component(tangent_start, 0), component(tangent_end, 0));
  const std::vector<double> sy = spline_slopes(t, y, component(tangent_start, 1), component(tangent_end, 1));
  std::vector<CurvePiece> pieces;
  for (size_t k = 0; k + 1 < points.size(); ++k) {
    const double h = t[k + 1] - t[k];
    pieces.push_back(CurvePiece::hermite(points[k], h * Vec2(sx[k], sy[k]), points[k + 1],
                                         h * Vec2(sx[k + 1], sy[k + 1])));
  }
  return pieces;
}

}  // namespace tubeswarm
