// Loading a scene: parse the YAML, apply --set overrides, validate everything that can be checked before
// a run (Assumptions 1 and 3 among them), and build the immutable Scene. Throws SceneError.
#pragma once

#include <string>
#include <vector>

#include "scene.hpp"

namespace tubeswarm {

// Largest swarm a scene may ask for; bigger ones are refused before anything is allocated.
inline constexpr long kMaxRobots = 2'000'000;

// Loads the scene file at `path`; `overrides` are --set texts "path.to.field=value".
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// Loads a scene from YAML text; `file` names it in messages.
Scene load_scene_text(const std::string& text, const std::string& file,
                      const std::vector<std::string>& overrides = {});

}  // namespace tubeswarm
