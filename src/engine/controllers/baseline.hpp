// The paper's comparison behind the seam: w_i = sat(u123, v_max), no distribution term.
#pragma once

#include <memory>

#include "engine/controller_api.hpp"
#include "engine/scene.hpp"

namespace tubeswarm {

// Its robots' commands on up to `threads` threads (each robot's its own: the same on any count).
std::unique_ptr<api::Controller> make_baseline(const ControllerParams& params, int threads);

}  // namespace tubeswarm
