// The scene's controller behind the seam (controller_api.hpp): one per run, kept in its state.
#pragma once

#include <memory>

#include "engine/controller_api.hpp"
#include "engine/scene.hpp"

namespace tubeswarm {

std::unique_ptr<api::Controller> make_controller(const Scene& scene, int threads);

}  // namespace tubeswarm
