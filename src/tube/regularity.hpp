// Assumption 1 of the paper: the tube is regular, no two cross-sections C(l) meet, checked on the tube's
// curvature against its widths (locally) and on its walls (globally).
#pragma once

#include <optional>
#include <string>

#include "tube/tube.hpp"
#include "tube/walls.hpp"

namespace tubeswarm {

// Why the tube is not regular, or nothing if it is; `walls` are this tube's (Walls(tube)), built once by the
// caller, which keeps them.
std::optional<std::string> regularity_violation(const Tube& tube, const Walls& walls);

}  // namespace tubeswarm
