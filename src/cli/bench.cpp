// tubeswarm bench: a scene timed without rendering, stage by stage and against Box2D alone; one JSON object.
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/commands.hpp"
#include "cli/flags.hpp"
#include "load/scene_error.hpp"
#include "run/bench.hpp"
#include "run/run.hpp"

namespace tubeswarm::cli {

namespace {

constexpr long kMaxBenchSteps = 1'000'000'000;
constexpr long kMaxBenchRepeats = 100;
constexpr double kMaxBenchBytes = 4e9;  // the command log bench replays through Box2D alone

struct BenchFlags {
  SceneOptions scene;
  std::optional<std::string> steps, repeat;
};

int bench_command(const std::shared_ptr<BenchFlags>& f) {
  const long steps = f->steps ? whole_number("--steps", *f->steps, 1, kMaxBenchSteps) : 0;
  const long repeats = f->repeat ? whole_number("--repeat", *f->repeat, 1, kMaxBenchRepeats) : 3;
  const Scene scene = load_scene_shown(f->scene.scene, f->scene.all_overrides());
  if (const double bytes = bench_memory_bytes(scene, steps); bytes > kMaxBenchBytes)
    throw SceneError(f->steps ? "command line (--steps " + *f->steps + ")" : scene.source, "",
                     "timing " + std::to_string(steps > 0 ? steps : scene.total_steps()) + " steps of " +
                         std::to_string(scene.robot_count()) + " robots keeps about " +
                         std::to_string(static_cast<long>(bytes / 1e9)) + " GB of commands for the Box2D-only "
                         "replay, more than the " + std::to_string(static_cast<long>(kMaxBenchBytes / 1e9)) +
                         " GB a bench may: expected fewer --steps");
  std::vector<BenchResult> runs;
  for (long k = 0; k < repeats; ++k) {
    StopOnSignal stop;
    runs.push_back(bench_scene(scene, steps, {&stop}));
    const BenchResult& report = runs.back();
    if (report.fault) {
      std::cerr << "tubeswarm: " << scene.source << ": the bench stopped at step " << report.steps
                << ": a robot's state became non-finite (tubeswarm run says where)\n";
      return kRuntimeFault;
    }
    if (stop_signal != 0) {
      std::cerr << "tubeswarm: bench stopped by " << signal_name(stop_signal) << " after "
                << report.steps << " steps of run " << k + 1 << " of " << repeats << "; no figures printed\n";
      return 128 + stop_signal;
    }
  }
  std::cout << to_json(scene, runs) << "\n";
  return 0;
}

const bool registered_bench = register_command({2, true, [](CLI::App& app) {
  auto f = std::make_shared<BenchFlags>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time a scene without rendering; print one JSON object (stage times, Box2D alone, memory)");
  add_scene_options(*cmd, f->scene);
  cmd->add_option("--steps", f->steps, "Steps to time (default: the scene's whole duration)");
  add_threads_flag(*cmd, f->scene, "Threads for the per-robot stages (0: every core)");
  cmd->add_option("--robots", f->scene.robots, "Keep only the scene's first N robots (robots.limit)");
  cmd->add_option("--repeat", f->repeat,
                  "Time the steps this many times, each from t = 0 (default 3): the JSON gives the median run "
                  "and the median, minimum and maximum of the times");
  return std::pair{cmd, CommandAction([f] { return bench_command(f); })};
}});

}  // namespace

}  // namespace tubeswarm::cli
