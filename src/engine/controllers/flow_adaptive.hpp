// The paper's controller behind the seam: v_i = sat(u123 + u4, v_max) (model.md section 5).
#pragma once

#include <memory>

#include "engine/controller_api.hpp"
#include "engine/scene.hpp"

namespace tubeswarm {

// Its robots' commands on up to `threads` threads (each robot's its own: the same on any count).
std::unique_ptr<api::Controller> make_flow_adaptive(const ControllerParams& params, int threads);

}  // namespace tubeswarm
