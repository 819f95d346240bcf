// Wall time of the paper's main scenario, 30 s of simulated time (3000 steps) without rendering, under
// each controller. The scene is loaded once, outside the timing; each iteration builds the Box2D world
// and runs to the end, metrics included. Run: build/tools/benchmarks/paper_narrow_bench
#include <benchmark/benchmark.h>

#include "run/bench.hpp"
#include "load/scene_loader.hpp"
#include "engine/simulation.hpp"

namespace {

using namespace tubeswarm;

void PaperNarrow30s(benchmark::State& bench, const char* controller) {
  const Scene scene = load_scene(std::string(TUBESWARM_SOURCE_DIR) + "/scenes/paper_narrow.yaml",
                                 {std::string("controller.type=") + controller});
  int exited = 0;
  for (auto _ : bench) {
    State state = initial_state(scene);
    run(scene, state);
    exited = state.exited();
    benchmark::DoNotOptimize(state.metrics_totals);
  }
  bench.counters["exited"] = exited;
  bench.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(scene.total_steps()), benchmark::Counter::kIsIterationInvariantRate);
}

// The same Box2D bodies stepped alone with the velocities a flow-adaptive run commanded: the floor that
// the physics engine sets under the whole step.
void Box2DOnly30s(benchmark::State& bench) {
  const Scene scene = load_scene(std::string(TUBESWARM_SOURCE_DIR) + "/scenes/paper_narrow.yaml");
  CommandLog log;
  State recorded = initial_state(scene);
  while (recorded.step < scene.total_steps()) {
    step(scene, recorded);
    log.record(scene, recorded);
  }
  for (auto _ : bench) bench.SetIterationTime(log.replay(scene));
}

BENCHMARK(Box2DOnly30s)->UseManualTime()->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(PaperNarrow30s, flow_adaptive, "flow_adaptive")
    ->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(PaperNarrow30s, baseline, "baseline")
    ->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
