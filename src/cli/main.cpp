// tubeswarm: the command line. Thin: parse arguments, load the scene, run, write outputs.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <csignal>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "bench.hpp"
#include "output.hpp"
#include "scene_error.hpp"
#include "scene_loader.hpp"
#include "simulation.hpp"

namespace {

using namespace tubeswarm;

constexpr int kBadInput = 2;            // exit status for any bad input
constexpr int kRuntimeFault = 3;        // exit status when a robot's state became non-finite

// The signal that asked the run to stop (SIGINT, SIGTERM), or 0. Signals are process-wide by nature.
volatile std::sig_atomic_t stop_signal = 0;

void on_stop_signal(int signo) { stop_signal = signo; }

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}
constexpr double kProgressSeconds = 0.5;  // [s] between progress updates on a terminal

struct SceneOptions {
  std::string scene;
  std::vector<std::string> overrides;
  std::string controller;
  double duration = 0.0;

  std::vector<std::string> all_overrides() const {
    std::vector<std::string> all;
    if (!controller.empty()) all.push_back("controller.type=" + controller);
    if (duration > 0.0) {
      std::ostringstream s;
      s.precision(17);
      s << "simulation.duration=" << duration;
      all.push_back(s.str());
    }
    all.insert(all.end(), overrides.begin(), overrides.end());
    return all;
  }
};

void add_scene_options(CLI::App& cmd, SceneOptions& o) {
  cmd.add_option("scene", o.scene, "Scene file (YAML); see docs/scene-format.md")->required();
  cmd.add_option("--set", o.overrides,
                 "Override a scene field, e.g. --set controller.k4=2 or --set robots.placement.0.grid.rows=3 "
                 "(repeatable; the value is YAML)")
      ->type_name("PATH=VALUE");
}

std::string describe(const Scene& s) {
  std::ostringstream out;
  out.precision(4);
  out << s.source << ": valid scene '" << s.name << "'\n";
  out << "  tube: " << (s.tube.closed() ? "closed loop" : "open") << ", length " << s.tube.length() << " m, area "
      << s.tube.area() << " m^2\n";
  const auto narrow = s.tube.narrow_sections(s.robots.safety_radius);
  out << "  narrow sections (r_s < r_c <= 2 r_s): " << narrow.size() << "\n";
  for (const NarrowSection& n : narrow) {
    const Vec2 p = s.tube.frame(n.at).point;
    out << "    l = " << n.from << " .. " << n.to << " m, narrowest r_c = " << n.min_radius << " m at l = " << n.at
        << " (x = " << p.x() << ", y = " << p.y() << ")\n";
  }
  out << "  robots: " << s.robot_count() << ", r_s = " << s.robots.safety_radius
      << " m, r_a = " << s.robots.avoidance_radius << " m\n";
  out << "  controller: " << to_string(s.controller.type) << ", k1..k4 = " << s.controller.k1 << ", "
      << s.controller.k2 << ", " << s.controller.k3 << ", " << s.controller.k4 << ", h = " << s.controller.h
      << " m, v_max = " << s.controller.v_max << " m/s\n";
  out << "  simulation: " << s.simulation.duration << " s at dt = " << s.simulation.dt << " s (" << s.total_steps()
      << " steps), metrics every " << s.output.every << " steps\n";
  return out.str();
}

int run_command(const SceneOptions& o, const std::string& out_dir, bool quiet) {
  const Scene scene = load_scene(o.scene, o.all_overrides());
  prepare_output_dir(out_dir);
  const auto start = std::chrono::steady_clock::now();
  const bool terminal = !quiet && ::isatty(STDERR_FILENO);
  auto last = start;
  State state = initial_state(scene);
  const RunOutcome outcome = run(scene, state, [&](const State& s) {
    if (stop_signal != 0) return false;
    if (terminal) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last).count() > kProgressSeconds) {
        last = now;
        std::fprintf(stderr, "\r  t = %.2f / %.2f s, %zu in the tube", s.time, scene.simulation.duration,
                     s.active.size());
      }
    }
    return true;
  });
  if (terminal) std::fprintf(stderr, "\r%60s\r", "");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const bool completed = outcome == RunOutcome::Completed;
  const std::string stopped_by = outcome != RunOutcome::Stopped ? "" : stop_signal == SIGINT ? "SIGINT" : "SIGTERM";
  write_run_outputs(out_dir, scene, state, wall, completed, stopped_by);
  if (outcome == RunOutcome::Fault) {
    std::fprintf(stderr,
                 "tubeswarm: %s: the run stopped at step %ld (t = %g s) in the %s stage: robot %d: %s; wrote "
                 "%s/metrics.csv and %s/summary.json up to t = %g s, marked incomplete\n",
                 scene.source.c_str(), state.fault.step, static_cast<double>(state.fault.step) * scene.simulation.dt,
                 state.fault.stage.c_str(), state.fault.robot, state.fault.what.c_str(), out_dir.c_str(),
                 out_dir.c_str(), state.time);
    return kRuntimeFault;
  }
  if (outcome == RunOutcome::Stopped) {
    std::fprintf(stderr, "tubeswarm: stopped by %s at t = %g s; wrote %s/metrics.csv and %s/summary.json, marked incomplete\n",
                 stopped_by.c_str(), state.time, out_dir.c_str(), out_dir.c_str());
    return 128 + stop_signal;
  }
  if (!quiet) {
    std::printf("%s (%s): %d robots, %d exited by t = %.2f s; contacts robot-robot %ld, robot-wall %ld; "
                "min robot distance %.4f m, min wall distance %.4f m; %.3f s\n",
                scene.name.c_str(), to_string(scene.controller.type), scene.robot_count(), state.exited(), state.time,
                state.contacts_robot_robot, state.contacts_robot_wall, state.min_robot_distance,
                state.min_wall_distance, wall);
    std::printf("wrote %s/metrics.csv and %s/summary.json\n", out_dir.c_str(), out_dir.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  install_stop_handlers();
  CLI::App app{
      "tubeswarm: robot swarms through virtual tubes under the flow-adaptive distribution controller\n"
      "(Zhang et al. 2025), on Box2D disc robots whose contacts check the controller's safety.",
      "tubeswarm"};
  app.set_version_flag("--version", "tubeswarm 0.1.0");
  app.require_subcommand(1);

  SceneOptions run_opts;
  std::string out_dir;
  bool quiet = false;
  CLI::App* run_cmd = app.add_subcommand("run", "Run a scene; write DIR/metrics.csv and DIR/summary.json");
  add_scene_options(*run_cmd, run_opts);
  run_cmd->add_option("--out", out_dir, "Output folder (created if missing)")->required();
  run_cmd->add_option("--controller", run_opts.controller, "Override controller.type")
      ->check(CLI::IsMember({"flow_adaptive", "baseline"}));
  run_cmd->add_option("--duration", run_opts.duration, "Override simulation.duration [s]")
      ->check(CLI::PositiveNumber);
  run_cmd->add_flag("--quiet,-q", quiet, "Print nothing but errors");
  int run_threads = -1;
  run_cmd->add_option("--threads", run_threads, "Threads for the per-robot stages (0: every core; results do not depend on it)")
      ->check(CLI::Range(0, 256));

  SceneOptions bench_opts;
  long bench_steps = 0, bench_robots = 0;
  int bench_threads = -1;
  CLI::App* bench_cmd = app.add_subcommand(
      "bench", "Time a scene without rendering; print one JSON object (stage times, Box2D alone, memory)");
  add_scene_options(*bench_cmd, bench_opts);
  bench_cmd->add_option("--steps", bench_steps, "Steps to time (default: the scene's whole duration)")
      ->check(CLI::PositiveNumber);
  bench_cmd->add_option("--threads", bench_threads, "Threads for the per-robot stages (0: every core)")
      ->check(CLI::Range(0, 256));
  bench_cmd->add_option("--robots", bench_robots, "Keep only the scene's first N robots (robots.limit)")
      ->check(CLI::PositiveNumber);

  SceneOptions validate_opts;
  CLI::App* validate_cmd = app.add_subcommand("validate", "Load and check a scene; describe it, or say what is wrong");
  add_scene_options(*validate_cmd, validate_opts);

  if (argc > 1 && argv[1][0] != '-') {  // name an unknown command, rather than CLI11's "A subcommand is required"
    const std::string command = argv[1];
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->get_name() == command;
    if (!known) {
      std::cerr << "tubeswarm: unknown command '" << command << "'; the commands are run, validate and bench "
                << "(tubeswarm --help)\n";
      return kBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }

  if (run_threads >= 0) run_opts.overrides.push_back("simulation.threads=" + std::to_string(run_threads));
  if (bench_threads >= 0) bench_opts.overrides.push_back("simulation.threads=" + std::to_string(bench_threads));
  if (bench_robots > 0) bench_opts.overrides.push_back("robots.limit=" + std::to_string(bench_robots));
  try {
    if (*run_cmd) return run_command(run_opts, out_dir, quiet);
    if (*bench_cmd) {
      const Scene scene = load_scene(bench_opts.scene, bench_opts.all_overrides());
      std::cout << to_json(scene, bench_scene(scene, bench_steps)) << "\n";
      return 0;
    }
    if (*validate_cmd) {
      const Scene scene = load_scene(validate_opts.scene, validate_opts.all_overrides());
      std::cout << describe(scene);
      return 0;
    }
  } catch (const SceneError& e) {
    std::cerr << "tubeswarm: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "tubeswarm: " << e.what() << "\n";
    return kBadInput;
  }
  return 0;
}
