#include "scene.hpp"

#include <cmath>

namespace tubeswarm {

long Scene::total_steps() const { return std::lround(simulation.duration / simulation.dt); }

const char* to_string(ControllerType type) {
  return type == ControllerType::FlowAdaptive ? "flow_adaptive" : "baseline";
}

}  // namespace tubeswarm
