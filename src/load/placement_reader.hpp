// The swarm's placement (robots.placement): grids, lists of positions and random blocks, each with its
// jitter, and the check of the swarm at t = 0 (Assumption 3), which names the entry each robot came from.
#pragma once

#include <string>
#include <vector>

#include "engine/scene.hpp"
#include "load/scene_limits.hpp"
#include "load/scene_values.hpp"
#include "load/yaml_reader.hpp"

namespace tubeswarm::load {

class PlacementReader {
 public:
  PlacementReader(const SceneLimits& limits, const GivenFields& given) : limits_(limits), given_(given) {}
  // Appends the robots of every entry of `v` to s.initial_positions (and s.placement_l, where known).
  void read(const YamlValue& v, Scene& s);
  // Keeps the first n robots (robots.limit).
  void keep_first(long n);
  // Assumption 3: every safety disc (and body) inside the tube at t = 0, none meeting another; fills
  // s.initial_coords on the way.
  void check_initial_swarm(Scene& s) const;

 private:
  std::vector<Vec2> read_positions(const YamlValue& body, const Scene& s);
  std::vector<Vec2> read_grid(const YamlValue& body, const Scene& s);
  std::vector<double> read_headings(const YamlValue& v, const std::string& kind, size_t count, const Scene& s);
  std::vector<Vec2> read_random(const YamlValue& body, const Scene& s, std::vector<double>& placed_l, bool& follows_seed);

  SceneLimits limits_;
  const GivenFields& given_;
  std::vector<YamlValue> robot_origin_;  // the placement entry each robot came from
  std::vector<double> robot_jitter_;     // [m] the jitter of that entry
};

}  // namespace tubeswarm::load
