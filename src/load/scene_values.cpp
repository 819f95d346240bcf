#include "load/scene_values.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "load/scene_limits.hpp"

namespace tubeswarm::load {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
std::string fmt(const Vec2& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")"; }
double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }
double radians(double deg) { return deg * std::numbers::pi / 180.0; }

Vec2 bounded_point(const YamlValue& v) {
  const Vec2 p = v.vec2();
  if (p.cwiseAbs().maxCoeff() > kMaxCoordinate)
    v.fail("coordinates must be within " + fmt(kMaxCoordinate) + " m of the origin, got " + fmt(p));
  return p;
}

Vec2 heading(const YamlValue& v) {
  const double deg = v.number();
  if (std::abs(deg) > 360.0) v.fail("expected a heading in degrees from +x, from -360 to 360, got " + v.shown());
  return Vec2(std::cos(radians(deg)), std::sin(radians(deg)));
}

double bounded_length(const YamlValue& v) {
  const double x = v.positive();
  if (x > kMaxCoordinate) v.fail("expected at most " + fmt(kMaxCoordinate) + " m, got " + v.shown());
  return x;
}

std::vector<YamlValue> bounded_items(const YamlValue& v, size_t min_count) {
  if (v.is_sequence() && v.node().size() > static_cast<size_t>(kMaxListEntries))
    v.fail("has " + std::to_string(v.node().size()) + " entries, more than the " + std::to_string(kMaxListEntries) + " allowed");
  return v.items(min_count);
}

void check_robot_budget(const YamlValue& at, double total, long max_robots) {
  if (total > static_cast<double>(max_robots))
    at.fail("asks for " + fmt(total) + " robots in all, more than the " + std::to_string(max_robots) +
            " a scene may have (they would need about " + fmt(total * kBytesPerRobot / 1e9) + " GB)");
}

int expression_column(const YamlValue& v, const ExpressionError& e) {
  const int length = static_cast<int>(v.node().Scalar().size());
  return std::clamp(e.position, 0, length) + (v.node().Tag() == "!" ? 1 : 0);
}

}  // namespace tubeswarm::load
