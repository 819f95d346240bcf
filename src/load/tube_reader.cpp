#include "load/tube_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "load/expression.hpp"
#include "load/scene_values.hpp"
#include "tube/regularity.hpp"

namespace tubeswarm::load {

namespace {

constexpr double kJoinTolerance = 1e-6;        // [m] gap allowed where two pieces meet
constexpr double kEndsMeetTolerance = 1e-3;    // [m] an open curve ending this near its start was meant closed
constexpr double kJoinAngleTolerance = 1e-4;   // [rad] tangent jump allowed where two pieces meet
constexpr double kExpressionStep = 0.01;       // [m] sampling step of width expressions
constexpr long kMaxExpressionSamples = 1'000'000;
constexpr long kDefaultParametricSegments = 256;
constexpr double kDerivativeStep = 1e-6;       // central differences, relative to the parameter range
constexpr double kJustBeforeEnd = 1e-12;       // [m] a closed tube's widths at its end, l = L - this, meet those at 0

}  // namespace

Tube TubeReader::read_tube(const YamlValue& v, const RobotParams& robots, Walls& walls) {
  YamlMap m(v);
  const bool closed = m.get("closed") ? m.get("closed")->boolean() : false;
  const Curve curve = read_curve(m.require("curve", "a list of pieces: line, arc, polyline, spline, parametric"), closed);
  WidthProfile upper, lower;
  const auto radius = m.get("radius");
  if (radius && (m.has("upper") || m.has("lower")))
    m.value().fail("give either radius (symmetric) or upper and lower, not both");
  if (radius) {
    upper = lower = read_width(*radius, curve);
  } else {
    upper = read_width(m.require("upper", "the upper width r_u(l), or give radius"), curve);
    lower = read_width(m.require("lower", "the lower width r_d(l), or give radius"), curve);
  }
  m.finish();
  Tube tube(curve, upper, lower);
  if (closed) {
    const double gap = std::max(std::abs(tube.r_u(0.0).value - tube.r_u(tube.length() - kJustBeforeEnd).value),
                                std::abs(tube.r_d(0.0).value - tube.r_d(tube.length() - kJustBeforeEnd).value));
    if (gap > kJoinTolerance)
      v.fail("on a closed tube the widths must meet again at l = L: they differ by " + fmt(gap) + " m");
  }
  for (double l : tube.samples(kExpressionStep)) {
    const double rc = tube.r_c(l).value;
    if (rc <= robots.safety_radius)
      v.fail("the tube is too narrow for the robots at l = " + fmt(l) + " m " + fmt(tube.frame(l).point) +
             ": its cross-section radius r_c = " + fmt(rc) + " m is not larger than r_s = " +
             fmt(robots.safety_radius) + " m");
  }
  walls = Walls(tube);
  if (const auto why = regularity_violation(tube, walls)) {
    // An open curve whose ends meet (an ellipse left open) crosses itself at C(0) = C(L): say what it meant.
    const Vec2 start = curve.frame(0.0).point, end = curve.frame(curve.length()).point;
    if (!closed && (start - end).norm() <= kEndsMeetTolerance)
      v.fail(*why + "; the curve ends where it starts, " + fmt(start) + ": for a ring, add closed: true to the tube");
    v.fail(*why);
  }
  return tube;
}

Curve TubeReader::read_curve(const YamlValue& v, bool closed) {
  std::vector<CurvePiece> pieces;
  CurveEnd end;
  Vec2 first_point = Vec2::Zero(), first_tangent = Vec2::Zero();
  for (const YamlValue& item : bounded_items(v, 1)) {
    std::vector<CurvePiece> more = read_piece(item, end);
    const CurveFrame start = more.front().frame(0.0);
    if (!pieces.empty()) {
      const double gap = (start.point - end.point).norm();
      if (gap > kJoinTolerance)
        item.fail("starts at " + fmt(start.point) + " but the previous piece ends at " + fmt(end.point) +
                  ": the pieces of the curve must join");
      const double turn = std::abs(std::atan2(cross(end.tangent, start.tangent), end.tangent.dot(start.tangent)));
      if (turn > kJoinAngleTolerance)
        item.fail("the tangent turns by " + fmt(degrees(turn)) +
                  " degrees where this piece joins the previous one: the generating curve must be C^1 "
                  "(match the end slopes, or round the corner with an arc)");
    } else {
      first_point = start.point;
      first_tangent = start.tangent;
    }
    for (CurvePiece& p : more) {
      if (p.length() <= kJoinTolerance) item.fail("has zero length");
      pieces.push_back(std::move(p));
    }
    if (static_cast<long>(pieces.size()) > kMaxPieces)
      item.fail("the curve has more than " + std::to_string(kMaxPieces) + " pieces (splines and polylines count each segment)");
    double length = 0.0;
    for (const CurvePiece& p : pieces) length += p.length();
    if (length > limits_.max_tube_length)
      item.fail("the curve is " + fmt(length) + " m long by here, more than the " + fmt(limits_.max_tube_length) +
                " m a tube may be");
    const CurveFrame last = pieces.back().frame(pieces.back().length());
    end = {true, last.point, last.tangent};
  }
  if (closed) {
    const double gap = (end.point - first_point).norm();
    const double turn = std::abs(std::atan2(cross(end.tangent, first_tangent), end.tangent.dot(first_tangent)));
    if (gap > kJoinTolerance)
      v.fail("the tube is closed but its curve ends at " + fmt(end.point) + ", not at its start " + fmt(first_point));
    if (turn > kJoinAngleTolerance)
      v.fail("the tube is closed but its curve's tangent turns by " + fmt(degrees(turn)) +
             " degrees where its end meets its start: a loop must close C^1");
  }
  return Curve(std::move(pieces), closed);
}

std::vector<CurvePiece> TubeReader::read_piece(const YamlValue& v, CurveEnd& end) {
  YamlMap outer(v);
  const std::string kind = outer.one_of({"line", "arc", "polyline", "spline", "parametric"}, "curve piece");
  YamlMap m(*outer.get(kind));
  outer.finish();
  std::vector<CurvePiece> pieces;
  if (kind == "line") pieces = read_line(m, end);
  else if (kind == "arc") pieces = read_arc(m, end);
  else if (kind == "polyline") pieces = read_polyline(m);  // starts at its first point
  else if (kind == "spline") pieces = read_spline(m);      // likewise
  else pieces = read_parametric(m);
  m.finish();
  return pieces;
}

Vec2 TubeReader::start_point(YamlMap& m, const CurveEnd& end, const std::string& piece) {
  if (auto from = m.get("from")) return bounded_point(*from);
  if (!end.defined) m.value().fail("the first piece of the curve needs 'from': the " + piece + "'s start point [x, y]");
  return end.point;
}

std::vector<CurvePiece> TubeReader::read_line(YamlMap& m, CurveEnd& end) {
  const Vec2 from = start_point(m, end, "line");
  if (m.has("to") && m.has("length")) m.value().fail("give either 'to' or 'length', not both");
  if (auto to = m.get("to")) {
    const Vec2 p = bounded_point(*to);
    if ((p - from).norm() <= kJoinTolerance) to->fail("the line ends where it starts, " + fmt(from) + ": zero length");
    return {CurvePiece::line(from, p)};
  }
  const YamlValue length = m.require("length", "'to' [x, y] or 'length' in metres");
  Vec2 t = end.tangent;
  if (auto h = m.get("heading")) t = heading(*h);
  else if (!end.defined) m.value().fail("a first line given by 'length' needs 'heading' (degrees from +x)");
  return {CurvePiece::line(from, from + bounded_length(length) * t)};
}

std::vector<CurvePiece> TubeReader::read_arc(YamlMap& m, CurveEnd& end) {
  const Vec2 from = start_point(m, end, "arc");
  Vec2 t = end.tangent;
  if (auto h = m.get("heading")) t = heading(*h);
  else if (!end.defined) m.value().fail("a first arc needs 'heading': its start direction in degrees from +x");
  const double radius = bounded_length(m.require("radius", "the arc's radius in metres"));
  const YamlValue angle_v = m.require("angle", "the turn in degrees, positive to the left (counter-clockwise)");
  const double angle = angle_v.number();
  if (angle == 0.0 || std::abs(angle) > 360.0) angle_v.fail("expected a turn in degrees, non-zero and at most 360 in size, got " + angle_v.shown());
  const Vec2 n = rotate_ccw(t);
  const Vec2 center = angle > 0.0 ? Vec2(from + radius * n) : Vec2(from - radius * n);
  const Vec2 radial = (from - center) / radius;
  return {CurvePiece::arc(center, radius, std::atan2(radial.y(), radial.x()), radians(angle))};
}

std::vector<CurvePiece> TubeReader::read_polyline(YamlMap& m) {
  const YamlValue points_v = m.require("points", "a list of at least two points [x, y]");
  std::vector<Vec2> p;
  for (const YamlValue& item : bounded_items(points_v, 2)) p.push_back(bounded_point(item));
  for (size_t k = 0; k + 1 < p.size(); ++k)
    if ((p[k + 1] - p[k]).norm() <= kJoinTolerance)
      points_v.items()[k + 1].fail("repeats the previous point " + fmt(p[k]) + ": degenerate polyline");
  // corner_radius: one radius for every corner, or a list of one per interior point (points 1 .. n-2).
  const std::optional<YamlValue> radius_v = m.get("corner_radius");
  const bool per_corner = radius_v && radius_v->is_sequence();
  std::vector<YamlValue> radius_items;
  std::vector<double> r(p.size(), 0.0);  // [m] r[k]: the radius at point k
  if (per_corner) {
    radius_items = radius_v->items();
    if (radius_items.size() != p.size() - 2)
      radius_v->fail("expected " + std::to_string(p.size() - 2) + " radii [m], one for each interior point of the " +
                     std::to_string(p.size()) + " points (or one number for every corner), got " +
                     std::to_string(radius_items.size()));
    for (size_t k = 1; k + 1 < p.size(); ++k) {
      r[k] = radius_items[k - 1].at_least(0.0);
      if (r[k] > kMaxCoordinate) radius_items[k - 1].fail("expected at most " + fmt(kMaxCoordinate) + " m");
    }
  } else if (radius_v) {
    const double all = radius_v->at_least(0.0);
    if (all > kMaxCoordinate) radius_v->fail("expected at most " + fmt(kMaxCoordinate) + " m");
    std::fill(r.begin(), r.end(), all);
  }
  // Round each corner with an arc of its radius tangent to both segments.
  std::vector<CurvePiece> out;
  Vec2 cursor = p[0];
  std::vector<double> cut(p.size(), 0.0);  // length taken off each side of corner k
  for (size_t k = 1; k + 1 < p.size(); ++k) {
    const Vec2 a = (p[k] - p[k - 1]).normalized(), b = (p[k + 1] - p[k]).normalized();
    const double turn = std::atan2(cross(a, b), a.dot(b));
    if (std::abs(turn) <= kJoinAngleTolerance) continue;
    if (r[k] == 0.0) {
      if (per_corner)
        radius_items[k - 1].fail("the polyline turns by " + fmt(degrees(turn)) + " degrees at point " + fmt(p[k]) +
                                 ": expected a radius above 0 there, so the curve is C^1");
      points_v.items()[k].fail("the polyline turns by " + fmt(degrees(turn)) +
                               " degrees here: give corner_radius so the curve is C^1");
    }
    cut[k] = r[k] * std::tan(std::abs(turn) / 2.0);
  }
  for (size_t k = 0; k + 1 < p.size(); ++k) {
    const double length = (p[k + 1] - p[k]).norm();
    if (cut[k] + cut[k + 1] <= length + kJoinTolerance) continue;
    if (!per_corner)
      points_v.items()[k + 1].fail("corner_radius " + fmt(r[k + 1] > 0.0 ? r[k + 1] : r[k]) +
                                   " m is too large for the segment from " + fmt(p[k]) + " to " + fmt(p[k + 1]));
    // Blame the corner whose arc takes more of the segment.
    const size_t blamed = cut[k + 1] >= cut[k] ? k + 1 : k;
    radius_items[blamed - 1].fail("radius " + fmt(r[blamed]) + " m is too large for the segment from " + fmt(p[k]) +
                                  " to " + fmt(p[k + 1]) + " (" + fmt(length) + " m long): the arcs at its ends take " +
                                  fmt(cut[k]) + " m and " + fmt(cut[k + 1]) + " m of it");
  }
  for (size_t k = 1; k < p.size(); ++k) {
    const Vec2 a = (p[k] - p[k - 1]).normalized();
    const Vec2 before = p[k] - cut[k] * a;
    if ((before - cursor).norm() > kJoinTolerance) out.push_back(CurvePiece::line(cursor, before));
    cursor = before;
    if (cut[k] == 0.0) continue;
    const Vec2 b = (p[k + 1] - p[k]).normalized();
    const double turn = std::atan2(cross(a, b), a.dot(b));
    const Vec2 n = rotate_ccw(a);
    const Vec2 center = turn > 0.0 ? Vec2(before + r[k] * n) : Vec2(before - r[k] * n);
    const Vec2 radial = (before - center) / r[k];
    out.push_back(CurvePiece::arc(center, r[k], std::atan2(radial.y(), radial.x()), turn));
    cursor = p[k] + cut[k] * b;
  }
  return out;
}

std::vector<CurvePiece> TubeReader::read_spline(YamlMap& m) {
  const YamlValue points_v = m.require("points", "a list of at least two points [x, y]");
  std::vector<Vec2> p;
  const std::vector<YamlValue> items = bounded_items(points_v, 2);
  for (const YamlValue& item : items) p.push_back(bounded_point(item));
  const std::string form = m.get("form") ? m.get("form")->choice({"y_of_x", "parametric"}) : "y_of_x";
  if (form == "y_of_x") {
    for (size_t k = 1; k < p.size(); ++k)
      if (!(p[k].x() > p[k - 1].x()))
        items[k].fail("x must increase from point to point in a spline y(x) (x = " + fmt(p[k].x()) +
                      " after " + fmt(p[k - 1].x()) + "); use form: parametric for other curves");
    std::optional<double> s0, s1;
    if (auto slopes = m.get("slopes")) {
      const std::vector<YamlValue> s = slopes->items(2);
      if (s.size() != 2) slopes->fail("expected [start, end] slopes dy/dx");
      s0 = s[0].number();
      s1 = s[1].number();
    }
    return spline_y_of_x(p, s0, s1);
  }
  for (size_t k = 1; k < p.size(); ++k)
    if ((p[k] - p[k - 1]).norm() <= kJoinTolerance)
      items[k].fail("repeats the previous point " + fmt(p[k - 1]) + ": degenerate spline knots");
  std::optional<Vec2> t0, t1;
  if (auto tangents = m.get("tangents")) {
    const std::vector<YamlValue> t = tangents->items(2);
    if (t.size() != 2) tangents->fail("expected [start, end] directions, each [x, y]");
    for (int k = 0; k < 2; ++k) {
      const Vec2 d = bounded_point(t[k]);
      if (d.norm() == 0.0) t[k].fail("a direction cannot be [0, 0]");
      (k == 0 ? t0 : t1) = d.normalized();
    }
  }
  return spline_parametric(p, t0, t1);
}

std::vector<CurvePiece> TubeReader::read_parametric(YamlMap& m) {
  const YamlValue xv = m.require("x", "an expression in s, such as \"10 * cos(s)\"");
  const YamlValue yv = m.require("y", "an expression in s, such as \"10 * sin(s)\"");
  const YamlValue range = m.require("s", "the parameter range [s0, s1]");
  const std::vector<YamlValue> sr = range.items(2);
  if (sr.size() != 2) range.fail("expected [s0, s1]");
  const double s0 = sr[0].number(), s1 = sr[1].number();
  if (!(s1 > s0)) range.fail("expected s1 > s0, got [" + fmt(s0) + ", " + fmt(s1) + "]");
  const long segments = m.get("segments") ? m.get("segments")->integer(1, kMaxPieces) : kDefaultParametricSegments;
  auto compile = [](const YamlValue& v) {
    try {
      return Expression(v.text(), "s", {{"pi", std::numbers::pi}, {"e", std::numbers::e}});
    } catch (const ExpressionError& e) {
      v.fail(std::string("bad expression: ") + e.what(), expression_column(v, e));
    }
  };
  const Expression fx = compile(xv), fy = compile(yv);
  auto at = [&](double s) {
    const Vec2 p(fx(s), fy(s));
    if (!p.allFinite()) m.value().fail("the curve is not finite at s = " + fmt(s) + ": " + fmt(p));
    if (p.cwiseAbs().maxCoeff() > kMaxCoordinate)
      m.value().fail("the curve leaves the " + fmt(kMaxCoordinate) + " m around the origin at s = " + fmt(s) + ": " + fmt(p));
    return p;
  };
  const double ds = (s1 - s0) / static_cast<double>(segments);
  const double h = kDerivativeStep * (s1 - s0);
  std::vector<CurvePiece> out;
  Vec2 p0 = at(s0), m0 = (at(s0 + h) - at(s0 - h)) / (2.0 * h);
  for (long k = 1; k <= segments; ++k) {
    const double s = s0 + ds * static_cast<double>(k);
    const Vec2 p1 = at(s), m1 = (at(s + h) - at(s - h)) / (2.0 * h);
    if (m1.norm() == 0.0 || m0.norm() == 0.0)
      m.value().fail("the curve stops (zero speed) near s = " + fmt(s) + ": it must be regular");
    out.push_back(CurvePiece::hermite(p0, ds * m0, p1, ds * m1));
    p0 = p1;
    m0 = m1;
  }
  return out;
}

double read_position(const YamlValue& v, const Curve& curve) {
  if (v.is_scalar()) {
    const double l = v.number();
    if (l < 0.0 || l > curve.length() + kJoinTolerance)
      v.fail("the position l = " + fmt(l) + " m is not on the tube, whose length is " + fmt(curve.length()) + " m");
    return l;
  }
  YamlMap m(v);
  const std::string axis = m.one_of({"x", "y"}, "position");
  const YamlValue target = *m.get(axis);
  m.finish();
  const double value = target.number();
  const auto l = curve.first_crossing(axis == "x" ? 0 : 1, value);
  if (!l) target.fail("the curve never reaches " + axis + " = " + fmt(value));
  return *l;
}

Vec2 read_point(const YamlValue& v, const Curve& curve) {
  if (v.is_sequence()) return bounded_point(v);
  YamlMap m(v);
  const double l = read_position(m.require("on_curve", "a position on the curve: l in metres or {x: ...}"), curve);
  const Vec2 offset = m.get("offset") ? bounded_point(*m.get("offset")) : Vec2::Zero();
  m.finish();
  return curve.point(l) + offset;
}

// Named pieces: each goes from the width the previous one ended at to its own, by its shape, up to `to`
// (the last one up to the exit by default); the first is constant and sets the width at the entrance.
WidthProfile TubeReader::read_width_pieces(const YamlValue& v, const Curve& curve) {
  const std::vector<std::pair<std::string, WidthShape>> names = {
      {"constant", WidthShape::Constant}, {"linear", WidthShape::Linear}, {"cosine", WidthShape::Cosine},
      {"smoothstep", WidthShape::Smoothstep}, {"smootherstep", WidthShape::Smootherstep}};
  std::vector<std::string> kinds;
  for (const auto& [name, shape] : names) kinds.push_back(name);
  std::vector<double> at = {0.0}, r;
  std::vector<WidthShape> shapes;
  const std::vector<YamlValue> items = bounded_items(v, 1);
  for (size_t k = 0; k < items.size(); ++k) {
    YamlMap piece(items[k]);
    const std::string name = piece.one_of(kinds, "width piece");
    const YamlValue value = *piece.get(name);
    const double width = bounded_length(value);
    if (!(width > 0.0)) value.fail("a width must be positive, got " + value.shown());
    const WidthShape shape = std::find_if(names.begin(), names.end(), [&](const auto& n) { return n.first == name; })->second;
    if (k == 0) {
      if (shape != WidthShape::Constant)
        items[k].fail("the first piece must be constant: {constant: R, to: ...} sets the width at the entrance, "
                      "and each later piece goes from the width before it to its own");
      r.push_back(width);  // at l = 0: the constant first piece's width
    } else if (shape == WidthShape::Constant && std::abs(width - r.back()) > kJoinTolerance) {
      value.fail("a constant piece keeps the width it starts with, " + fmt(r.back()) + " m, not " + fmt(width) +
                 " m: use linear, cosine, smoothstep or smootherstep to change it");
    }
    const std::optional<YamlValue> to = piece.get("to");
    const double end = to ? read_position(*to, curve) : curve.length();
    if (!to && k + 1 < items.size()) items[k].fail("missing field 'to' (where this piece ends: l in metres, or {x: ...}); only the last piece may leave it out, to end at the exit");
    piece.finish();
    if (!(end > at.back()))
      (to ? *to : items[k]).fail("pieces must move along the tube: this one ends at l = " + fmt(end) + " m, not after l = " + fmt(at.back()) + " m");
    at.push_back(end);
    r.push_back(width);
    shapes.push_back(shape);
  }
  return WidthProfile::shaped(std::move(at), std::move(r), std::move(shapes));
}

WidthProfile TubeReader::read_width(const YamlValue& v, const Curve& curve) {
  if (v.is_scalar()) return WidthProfile::constant(bounded_length(v));
  YamlMap m(v);
  const std::string kind = m.one_of({"piecewise", "table", "expression", "pieces"}, "width form");
  const YamlValue body = *m.get(kind);
  m.finish();
  if (kind == "pieces") return read_width_pieces(body, curve);
  if (kind == "expression") {
    Expression r = [&] {
      try {
        return Expression(body.text(), "l", {{"L", curve.length()}, {"pi", std::numbers::pi}, {"e", std::numbers::e}});
      } catch (const ExpressionError& e) {
        body.fail(std::string("bad expression: ") + e.what(), expression_column(body, e));
      }
    }();
    const long n = std::clamp(static_cast<long>(std::ceil(curve.length() / kExpressionStep)), 16L, kMaxExpressionSamples);
    const double step = curve.length() / static_cast<double>(n), h = kDerivativeStep * curve.length();
    std::vector<double> values(n + 1), slopes(n + 1);
    for (long k = 0; k <= n; ++k) {
      const double l = step * static_cast<double>(k);
      values[k] = r(l);
      slopes[k] = (r(l + h) - r(l - h)) / (2.0 * h);
      if (!std::isfinite(values[k]) || !std::isfinite(slopes[k]))
        body.fail("the width is not finite at l = " + fmt(l) + " m");
      if (values[k] <= 0.0) body.fail("the width must be positive, but is " + fmt(values[k]) + " m at l = " + fmt(l) + " m");
      if (values[k] > kMaxCoordinate) body.fail("the width must be at most " + fmt(kMaxCoordinate) + " m, but is " + fmt(values[k]) + " m at l = " + fmt(l) + " m");
    }
    return WidthProfile::sampled(0.0, step, std::move(values), std::move(slopes));
  }
  std::vector<double> at, r;
  for (const YamlValue& item : bounded_items(body, 2)) {
    YamlMap knot(item);
    const YamlValue pos = knot.require("at", "a position: l in metres, or {x: ...}");
    const double l = read_position(pos, curve);
    const YamlValue rv = knot.require("r", "the width in metres at this position");
    const double value = rv.number();
    if (!(value > 0.0)) rv.fail("a width must be positive, got " + rv.shown());
    if (value > kMaxCoordinate) rv.fail("a width must be at most " + fmt(kMaxCoordinate) + " m, got " + rv.shown());
    knot.finish();
    if (!at.empty() && !(l > at.back()))
      pos.fail("positions must increase along the tube: l = " + fmt(l) + " m after l = " + fmt(at.back()) + " m");
    at.push_back(l);
    r.push_back(value);
  }
  return kind == "piecewise" ? WidthProfile::piecewise(at, r) : WidthProfile::table(at, r);
}

}  // namespace tubeswarm::load
