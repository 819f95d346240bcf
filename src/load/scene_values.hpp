// The values of a scene as the loader reads them: points, headings, lengths and lists within the loader's
// limits, numbers as messages show them, and the fields the whole-scene checks blame, as given.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/geometry.hpp"
#include "load/expression.hpp"
#include "load/yaml_reader.hpp"

namespace tubeswarm::load {

inline constexpr double kBytesPerRobot = 1024.0;  // rough memory per robot, for refusing huge swarms
// No more discs of radius r fit in a disc of radius R than (R / r)^2 times the densest packing's share of
// the plane, pi / (2 sqrt 3) = 0.9069 (hexagonal; rounded up): the bound of every neighbour count below.
inline constexpr double kDiscPacking = 0.907;

// 6 significant digits: "1.5", "(2, -0.25)".
std::string fmt(double v);
std::string fmt(const Vec2& p);
double degrees(double rad);
double radians(double deg);

// A point [x, y] with both coordinates within kMaxCoordinate.
Vec2 bounded_point(const YamlValue& v);
// A direction given in degrees from +x, within one turn either way (cos and sin of 1e100 degrees are noise).
Vec2 heading(const YamlValue& v);
// A positive length within kMaxCoordinate.
double bounded_length(const YamlValue& v);
// The entries of a list with at most kMaxListEntries of them.
std::vector<YamlValue> bounded_items(const YamlValue& v, size_t min_count);
// Refuses a placement that would bring the swarm to more than max_robots, before allocating it.
void check_robot_budget(const YamlValue& at, double total, long max_robots);
// Column offset of an expression error inside its YAML scalar (past an opening quote, at most its end).
int expression_column(const YamlValue& v, const ExpressionError& e);

// The fields that the checks of a whole scene (work_budget.hpp, physics_limits.hpp) blame when the scene
// gave them; each empty if the scene left it to its default.
struct GivenFields {
  std::optional<YamlValue> bandwidth;  // controller.h or kde_cutoff as given, where the work is blamed
  std::optional<YamlValue> controller_type;
  std::optional<YamlValue> comm_radius, report_lifetime;
  std::optional<YamlValue> v_max, dt, velocity_noise, position_noise, body_radius, h, max_turn_rate;
};

}  // namespace tubeswarm::load
