// The seam's plain vectors to and from Eigen's, for the built-in controllers.
#pragma once

#include "base/geometry.hpp"
#include "engine/controller_api.hpp"

namespace tubeswarm {

inline Vec2 to_vec2(const api::Vector& v) { return Vec2(v.x, v.y); }
inline api::Vector to_api(const Vec2& v) { return {v.x(), v.y()}; }

}  // namespace tubeswarm
