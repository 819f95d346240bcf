// What Box2D and the tube can represent, checked before anything runs: each limit with its reason (the
// physics would otherwise clip or freeze the motion without a word), refused at the field that breaks it.
#pragma once

#include "engine/scene.hpp"
#include "load/scene_values.hpp"

namespace tubeswarm::load {

// A 2-D Gaussian draw beyond 6 sigma in norm: exp(-18) = 1.5e-8 of them (such a draw is a runtime fault).
inline constexpr double kNoiseReach = 6.0;

// v_max dt and max_turn_rate dt within a Box2D step's reach, the noise too; a body that passes the
// narrowest cross-section; a position noise and a bandwidth that still say something of the tube.
void check_physics(const Scene& s, const GivenFields& given);

}  // namespace tubeswarm::load
