// libFuzzer target: any bytes through the scene loader and validator. A SceneError is the expected answer to
// bad input; anything else escaping (another exception, a crash, a sanitizer report, a hang) is a bug.
// Build and run: tools/fuzz.sh SECONDS
#include <cstddef>
#include <cstdint>
#include <string>

#include "scene_error.hpp"
#include "scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Tighter size limits than the tool's, so that a large but valid scene is not taken for a hang under the
  // sanitizers' slowdown; every check is the same.
  tubeswarm::SceneLimits limits;
  limits.max_robots = 20'000;
  limits.max_tube_length = 1'000.0;
  try {
    const tubeswarm::Scene scene = tubeswarm::load_scene_text(text, "fuzz.yaml", {}, limits);
    (void)scene.robot_count();
  } catch (const tubeswarm::SceneError&) {
  }
  return 0;
}
