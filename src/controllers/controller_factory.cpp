#include "controllers/controller_factory.hpp"

#include "controllers/baseline.hpp"
#include "controllers/decentralized.hpp"
#include "controllers/flow_adaptive.hpp"
#include "controllers/plugin.hpp"

namespace tubeswarm {

std::unique_ptr<api::Controller> make_controller(const Scene& scene, int threads) {
  switch (scene.controller.type) {
    case ControllerType::FlowAdaptive: return make_flow_adaptive(scene.controller, threads);
    case ControllerType::Baseline: return make_baseline(scene.controller, threads);
    case ControllerType::Decentralized: return make_decentralized(scene, threads);
    case ControllerType::Plugin: return make_plugin_controller(scene);
  }
  return make_flow_adaptive(scene.controller, threads);
}

}  // namespace tubeswarm
