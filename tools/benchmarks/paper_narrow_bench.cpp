// Wall time of the paper's main scenario, 30 s of simulated time (3000 steps) without rendering, under
// each controller. The scene is loaded once, outside the timing; each iteration builds the Box2D world
// and runs to the end, metrics included. Run: build/tools/benchmarks/paper_narrow_bench
#include <cmath>

#include <benchmark/benchmark.h>

#include "scene_loader.hpp"
#include "simulation.hpp"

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
    benchmark::DoNotOptimize(state.rows.data());
  }
  bench.counters["exited"] = exited;
  bench.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(scene.total_steps()), benchmark::Counter::kIsIterationInvariantRate);
}

// The same Box2D bodies stepped alone with the velocities a flow-adaptive run commanded: the floor that
// the physics engine sets under the whole step.
void Box2DOnly30s(benchmark::State& bench) {
  const Scene scene = load_scene(std::string(TUBESWARM_SOURCE_DIR) + "/scenes/paper_narrow.yaml");
  std::vector<std::vector<std::pair<int, Vec2>>> commands;  // per step: (robot, velocity)
  State recorded = initial_state(scene);
  while (recorded.step < scene.total_steps()) {
    step(scene, recorded);
    std::vector<std::pair<int, Vec2>> cmd;
    for (int i = 0; i < scene.robot_count(); ++i)
      if (!std::isnan(recorded.exit_time[i]) && recorded.exit_time[i] == recorded.time) cmd.emplace_back(i, Vec2(NAN, NAN));
      else if (std::isnan(recorded.exit_time[i])) cmd.emplace_back(i, recorded.vel.col(i));
    commands.push_back(std::move(cmd));
  }
  const SimulationParams& sim = scene.simulation;
  for (auto _ : bench) {
    PhysicsWorld world(scene);
    for (const auto& cmd : commands) {
      for (const auto& [i, v] : cmd)
        if (!std::isnan(v.x())) world.set_velocity(i, v);
      world.step(sim.dt, sim.velocity_iterations, sim.position_iterations);
      for (const auto& [i, v] : cmd)
        if (std::isnan(v.x())) world.remove(i);
    }
    benchmark::DoNotOptimize(world.position(0));
  }
}

BENCHMARK(Box2DOnly30s)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(PaperNarrow30s, flow_adaptive, "flow_adaptive")
    ->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(PaperNarrow30s, baseline, "baseline")
    ->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
