// The flow-adaptive controller on local information only (docs/decentralized.md; the paper's conclusion):
// each robot estimates rho_hat and its gradient from the neighbours it senses within sensing_radius,
// normalised by its own count of N, and R_O (so rho_d and A) from the reports it has heard
// (consensus.hpp). u1, u2 and u3 are the tool's, untouched: safety does not depend on communication.
#pragma once

#include <memory>

#include "engine/controller_api.hpp"
#include "engine/scene.hpp"

namespace tubeswarm {

// The scene must outlive the controller (it lives in the state of a run of this scene).
std::unique_ptr<api::Controller> make_decentralized(const Scene& scene, int threads);

}  // namespace tubeswarm
