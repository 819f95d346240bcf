// libFuzzer target: any bytes through the scene loader and validator. A SceneError is the expected answer to
// bad input; anything else escaping (another exception, a crash, a sanitizer report, a hang) is a bug.
// Build and run: tools/fuzz.sh SECONDS
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "load/scene_error.hpp"
#include "load/scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Tighter size limits than the tool's, so that a large but valid scene is not taken for a hang under the
  // sanitizers' slowdown; every check is the same.
  tubeswarm::SceneLimits limits;
  limits.max_robots = 2'000;  // 10,000-robot scenes take 6-11 s to validate under ASan: a false hang
  limits.max_tube_length = 1'000.0;
  // Leading "#set PATH=VALUE" lines (YAML comments) become --set overrides, so the command line's path is
  // fuzzed too.
  std::vector<std::string> overrides;
  for (size_t at = 0; text.compare(at, 5, "#set ") == 0;) {
    const size_t end = text.find('\n', at);
    overrides.push_back(text.substr(at + 5, end == std::string::npos ? std::string::npos : end - at - 5));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  try {
    const tubeswarm::Scene scene = tubeswarm::load_scene_text(text, "fuzz.yaml", tubeswarm::set_overrides(overrides), limits);
    (void)scene.robot_count();
  } catch (const tubeswarm::SceneError&) {
  }
  return 0;
}
