// robots.inflow and robots.recycle: the arrival schedule, the spawn line's slots and the ids reserved for
// arrivals (docs/traffic.md). Read once the tube, the placement and the safety block are known.
#pragma once

#include <optional>

#include "engine/scene.hpp"
#include "load/scene_limits.hpp"
#include "load/yaml_reader.hpp"

namespace tubeswarm::load {

// Fills s.inflow from robots.inflow (a mapping) and robots.recycle (a boolean), either of which may be absent.
void read_inflow(const std::optional<YamlValue>& inflow, const std::optional<YamlValue>& recycle, Scene& s,
                 const SceneLimits& limits);

}  // namespace tubeswarm::load
