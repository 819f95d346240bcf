// Loading a scene: parse the YAML, apply --set overrides, validate everything that can be checked before
// a run (Assumptions 1 and 3 among them), and build the immutable Scene. Throws SceneError.
#pragma once

#include <string>
#include <vector>

#include "engine/scene.hpp"
#include "load/scene_limits.hpp"
#include "load/scene_override.hpp"

namespace tubeswarm {

// Loads the scene file at `path`; `overrides` replace fields ("path.to.field=value"), each named in messages
// by the flag that set it (such as "--duration 0") or as "--set path.to.field=value".
Scene load_scene(const std::string& path, const std::vector<Override>& overrides = {}, const SceneLimits& limits = {});

// The text of a YAML file (`what` names it in messages: "scene file", "sweep spec"), read in pieces and cut
// at kMaxSceneBytes whatever kind of file it is; a stop signal ends a read that waits.
std::string read_yaml_file(const std::string& path, const std::string& what);

// Loads a scene from YAML text; `file` names it in messages.
Scene load_scene_text(const std::string& text, const std::string& file,
                      const std::vector<Override>& overrides = {}, const SceneLimits& limits = {});

// The plain --set texts "path.to.field=value" as overrides.
std::vector<Override> set_overrides(const std::vector<std::string>& assignments);

}  // namespace tubeswarm
