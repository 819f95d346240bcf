#include "engine/controllers/controller_factory.hpp"

#include <stdexcept>

#include "engine/controllers/baseline.hpp"
#include "engine/controllers/decentralized.hpp"
#include "engine/controllers/flow_adaptive.hpp"
#include "engine/controllers/plugin.hpp"

namespace tubeswarm {

std::unique_ptr<api::Controller> make_controller(const Scene& scene, int threads) {
  switch (scene.controller.type) {
    case ControllerType::FlowAdaptive: return make_flow_adaptive(scene.controller, threads);
    case ControllerType::Baseline: return make_baseline(scene.controller, threads);
    case ControllerType::Decentralized: return make_decentralized(scene, threads);
    case ControllerType::Plugin: return make_plugin_controller(scene);
    case ControllerType::Python:
      throw std::runtime_error("controller.type python is given its controller by the Python module (docs/python.md)");
  }
  return make_flow_adaptive(scene.controller, threads);
}

}  // namespace tubeswarm
