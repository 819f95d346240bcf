// The loader's limits: what keeps a hostile scene from making it hang or allocate without bound, and the
// limits of one load a caller may tighten (the fuzzer) or loosen (validate --no-plugins).
#pragma once

#include <cstddef>

namespace tubeswarm {

inline constexpr long kMaxRobots = 2'000'000;          // bigger swarms are refused before anything is allocated
inline constexpr double kMaxTubeLength = 10'000.0;     // [m]
inline constexpr double kMaxCoordinate = 1e6;          // [m] largest |x|, |y|, radius or width
inline constexpr long kMaxPieces = 10'000;             // curve pieces after expansion (splines, polylines, ...)
inline constexpr long kMaxListEntries = 100'000;       // points of a piece, knots of a width
inline constexpr size_t kMaxSections = 64;            // output.sections: each adds three metrics columns
inline constexpr double kMaxInflowRate = 1000.0;      // [robots/s] robots.inflow's rate
inline constexpr double kMaxHeadingDegrees = 3600.0;  // [deg] a robot's heading given at t = 0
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
  bool python_controllers = false;  // true: controller.type python is accepted (the Python module runs it)
};

}  // namespace tubeswarm
