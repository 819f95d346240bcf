// libFuzzer target: any bytes as a sweep spec, through its reader, its checks against the scene and the
// plan. A SceneError is the expected answer to bad input; anything else escaping (another exception, a
// crash, a sanitizer report, a hang) is a bug. The spec stands in scenes/sweeps/, so that the seeds'
// "scene: ../paper_narrow.yaml" resolves. Build and run: tools/fuzz.sh SECONDS sweep_spec_fuzzer
#include <cstddef>
#include <cstdint>
#include <string>

#include "load/scene_error.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Plugins are not loaded: a fuzzed spec must not run whatever library it names.
    const tubeswarm::SweepSpec spec =
        tubeswarm::load_sweep_spec_text(text, TUBESWARM_SOURCE_DIR "/scenes/sweeps/fuzz.yaml", false);
    const tubeswarm::SweepPlan plan = tubeswarm::plan_sweep(spec, "scene text", "fuzz");
    (void)plan.runs.size();
  } catch (const tubeswarm::SceneError&) {
  }
  return 0;
}
