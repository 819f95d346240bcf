// A double in [0, 1) from the 53 high bits of one draw: the same on every platform and standard library for
// the same seed (std::uniform_real_distribution is not). The robots' placements and the perturbations use it.
#pragma once

#include <random>

namespace tubeswarm {

inline double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace tubeswarm
