// Loading a scene: parse the YAML, apply --set overrides, validate everything that can be checked before
// a run (Assumptions 1 and 3 among them), and build the immutable Scene. Throws SceneError.
#pragma once

#include <string>
#include <vector>

#include "scene.hpp"
#include "scene_override.hpp"

namespace tubeswarm {

// Limits that keep a hostile scene from making the loader hang or allocate without bound.
inline constexpr long kMaxRobots = 2'000'000;          // bigger swarms are refused before anything is allocated
inline constexpr double kMaxTubeLength = 10'000.0;     // [m]
inline constexpr double kMaxCoordinate = 1e6;          // [m] largest |x|, |y|, radius or width
inline constexpr long kMaxPieces = 10'000;             // curve pieces after expansion (splines, polylines, ...)
inline constexpr long kMaxListEntries = 100'000;       // points of a piece, knots of a width
inline constexpr long kMaxSceneBytes = 64L << 20;      // the scene file
inline constexpr long kMinFrameSize = 32;              // [px] a rendered frame's width or height
inline constexpr long kMaxFrameWidth = 7680;           // [px] 8K
inline constexpr long kMaxFrameHeight = 4320;
inline constexpr long kMaxFps = 240;
inline constexpr double kMaxKernelEvaluations = 5e9;  // per step, KDE and density error: about 3 s on one core (6 s
                                                       // measured for two output steps, h = 3.2e-4 m on a 20 m tube of radius 3)

// Limits of one load, the defaults above unless a caller (such as the fuzzer) asks for tighter ones.
struct SceneLimits {
  long max_robots = kMaxRobots;
  double max_tube_length = kMaxTubeLength;  // [m]
  bool load_plugins = true;  // false: a plugin scene is checked without loading (running) its library
};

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
