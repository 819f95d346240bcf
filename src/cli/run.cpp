// tubeswarm run: a scene run without rendering; metrics.csv, contacts.csv, violations.csv, stalls.csv and
// summary.json (docs/outputs.md).
#include <cstdio>
#include <memory>

#include <unistd.h>

#include "base/stopwatch.hpp"
#include "cli/command.hpp"
#include "cli/commands.hpp"
#include "cli/flags.hpp"
#include "engine/simulation.hpp"
#include "load/preflight.hpp"
#include "run/output.hpp"
#include "run/run.hpp"
#include "trajectories/trajectory_module.hpp"

namespace tubeswarm::cli {

namespace {

// "t = ... / ... s, N in the tube" on a terminal, at most every kProgressSeconds, cleared at the end.
class RunProgress : public RunObserver {
 public:
  RunProgress(double duration, bool terminal) : duration_(duration), terminal_(terminal) {}
  void stepped(std::vector<Take>& takes) override {
    if (!terminal_ || seconds_since(last_) <= kProgressSeconds) return;
    last_ = Clock::now();
    const State& s = takes.front().state;
    std::fprintf(stderr, "\r  t = %.2f / %.2f s, %zu in the tube", s.time, duration_, s.active.size());
  }
  void finished(std::vector<Take>&) override {
    if (terminal_) std::fprintf(stderr, "\r%60s\r", "");
  }

 private:
  double duration_;
  bool terminal_;
  Clock::time_point last_ = Clock::now();
};

int run_command(const SceneOptions& o, const std::string& out_dir, bool quiet) {
  const Scene scene = load_scene_shown(o.scene, o.all_overrides());
  const TrajectoryModule* trajectories = nullptr;
  if (!trajectory_writer({&scene}, trajectories)) return 1;
  const OutputFolder folder(out_dir, expected_output_bytes(scene));
  if (!quiet) std::fputs(replaced_note(folder, out_dir).c_str(), stderr);
  RunFiles files(out_dir);
  if (!quiet) std::printf("%s (%s): safety preflight\n%s", scene.name.c_str(), scene.source.c_str(),
                          describe(safety_preflight(scene), scene).c_str());
  const Clock::time_point start = Clock::now();
  State state = initial_state(scene);
  StopOnSignal stop;
  RunProgress progress(scene.simulation.duration, !quiet && ::isatty(STDERR_FILENO));
  std::vector<RunObserver*> observers = {&files, &stop, &progress};
  std::unique_ptr<RunObserver> trajectory_file;
  if (trajectories) observers.push_back((trajectory_file = trajectories->open(scene, out_dir, 0)).get());
  const RunOutcome outcome = run(scene, state, observers);
  const double wall = seconds_since(start);
  const bool completed = outcome == RunOutcome::Completed;
  files.publish(scene, state, wall, completed, stopped_by(outcome));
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
                 stopped_by(outcome).c_str(), state.time, out_dir.c_str(), out_dir.c_str());
    return 128 + stop_signal;
  }
  if (!quiet) {
    print_run(scene, state, wall);
    std::printf("wrote %s/metrics.csv, contacts.csv, violations.csv, stalls.csv and summary.json\n", out_dir.c_str());
  }
  return 0;
}

struct RunFlags {
  SceneOptions scene;
  std::string out;
  bool quiet = false;
};

const bool registered_run = register_command({1, true, [](CLI::App& app) {
  auto f = std::make_shared<RunFlags>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scene; write DIR/metrics.csv and DIR/summary.json");
  add_scene_options(*cmd, f->scene);
  cmd->add_option("--out", f->out, "Output folder (created if missing)")->required();
  add_controller_flag(*cmd, f->scene);
  add_duration_flag(*cmd, f->scene);
  cmd->add_flag("--quiet,-q", f->quiet, "Print nothing but errors");
  add_threads_flag(*cmd, f->scene, "Threads for the per-robot stages (0: every core; results do not depend on it)");
  return std::pair{cmd, CommandAction([f] { return run_command(f->scene, f->out, f->quiet); })};
}});

}  // namespace

}  // namespace tubeswarm::cli
