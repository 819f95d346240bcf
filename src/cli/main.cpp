// tubeswarm: the command line. Thin: parse arguments, load the scene, run, write outputs.
#include <charconv>
#include <chrono>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <csignal>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "bench.hpp"
#include "controllers/plugin.hpp"
#include "cli/commands.hpp"
#include "file_system.hpp"
#include "output.hpp"
#include "preflight.hpp"
#include "programs.hpp"
#include "render/renderer_module.hpp"
#include "run.hpp"
#include "trajectories/trajectory_module.hpp"
#include "scene_error.hpp"
#include "scene_loader.hpp"
#include "simulation.hpp"

namespace {

using namespace tubeswarm;
using namespace tubeswarm::cli;

void on_stop_signal(int signo) {
  if (stop_signal == 0) stop_signal = signo;  // the first names the stop
}
void on_write_signal(int) {}  // the write that raised it fails instead (EPIPE, EFBIG)

// Progress of long loading on a terminal: "placing robots at random: 12345 / 1000000", twice a second.
bool load_progress_shown = false;
void print_load_progress(const char* doing, long done, long total) {
  static auto last = std::chrono::steady_clock::now();
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last).count() < 0.5) return;
  last = now;
  load_progress_shown = true;
  std::fprintf(stderr, "\r  %s: %ld / %ld   ", doing, done, total);
}

// load_scene, then the progress line cleared if one was shown.
Scene load_scene_shown(const std::string& path, const std::vector<Override>& overrides, const SceneLimits& limits = {}) {
  struct Clear {
    ~Clear() {
      if (load_progress_shown) std::fprintf(stderr, "\r%70s\r", "");
      load_progress_shown = false;
    }
  } clear;
  return load_scene(path, overrides, limits);
}

// A step that has not ended kStuckStepSeconds after a stop signal (a plugin that never returns) cannot be
// stopped cleanly: the process says so and exits 128 + the signal, its outputs unpublished (their
// temporaries are cleared by the next command in the folder).
void watch_for_stuck_steps() {
  std::thread([] {
    while (stop_signal == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const int signo = stop_signal;
    const long step = steps_begun.load();
    std::this_thread::sleep_for(std::chrono::duration<double>(kStuckStepSeconds));
    if (!in_step.load() || steps_begun.load() != step) return;  // the step ended: the stop is the run's
    const std::string line = "tubeswarm: a step did not end within " + std::to_string(static_cast<int>(kStuckStepSeconds)) +
                             " s of " + signal_name(signo) + " (a controller plugin that does not return?): exiting " +
                             "without publishing the run's outputs\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line.data(), line.size());
    ::_exit(128 + signo);
  }).detach();
}

void install_stop_handlers() {
  watch_for_stuck_steps();
  struct sigaction action {};
  sigemptyset(&action.sa_mask);  // no SA_RESTART: a blocking read or wait returns EINTR and sees the stop
  action.sa_handler = on_stop_signal;
  for (int signo : kStopSignals) sigaction(signo, &action, nullptr);
  for (int signo = SIGRTMIN; signo <= SIGRTMAX; ++signo) sigaction(signo, &action, nullptr);
  action.sa_handler = on_write_signal;  // a handler, not SIG_IGN, so that children start with the default
  for (int signo : kWriteSignals) sigaction(signo, &action, nullptr);
}
constexpr double kProgressSeconds = 0.5;  // [s] between progress updates on a terminal

constexpr long kMaxBenchSteps = 1'000'000'000;
constexpr long kMaxBenchRepeats = 100;
constexpr double kMaxBenchBytes = 4e9;  // the command log bench replays through Box2D alone

// A whole number given to a flag, from lo to hi; a located error otherwise.
long whole_number(const std::string& flag, const std::string& text, long lo, long hi) {
  long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi)
    throw SceneError("command line (" + flag + " " + text + ")", "",
                     "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + text + "'");
  return v;
}

// Checks of flags that are not scene fields, in the words scene fields' errors use (CLI11's own say "Value 0
// not in range 1 to 64"); CLI11 prefixes the flag, and main() words the whole as "command line (--flag): ...".
CLI::Validator whole_number_in(long lo, long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        long v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi)
          return "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + text + "'";
        return "";
      },
      "N in " + std::to_string(lo) + ".." + std::to_string(hi));
}

CLI::Validator one_of(const std::vector<std::string>& choices) {
  std::string list;
  for (size_t k = 0; k < choices.size(); ++k)
    list += (k == 0 ? "" : k + 1 == choices.size() ? " or " : ", ") + choices[k];
  return CLI::Validator(
      [choices, list](std::string& text) -> std::string {
        for (const std::string& c : choices)
          if (text == c) return "";
        return "expected " + list + ", got '" + text + "'";
      },
      list);
}

// A flag that sets a scene field becomes an override the scene loader checks as it checks the file, and
// names as the flag: "--width -2" is refused as render.width would be, never dropped.
Override flag_override(const std::string& flag, const std::string& path, const std::string& value) {
  return {path + "=" + value, flag + " " + value};
}

struct SceneOptions {
  std::string scene;
  std::vector<std::string> overrides;
  std::string controller;
  std::optional<std::string> duration, threads, robots;  // robots: bench's --robots

  std::vector<Override> all_overrides() const {
    std::vector<Override> all;
    if (!controller.empty()) all.push_back(flag_override("--controller", "controller.type", controller));
    if (duration) all.push_back(flag_override("--duration", "simulation.duration", *duration));
    if (threads) all.push_back(flag_override("--threads", "simulation.threads", *threads));
    if (robots) all.push_back(flag_override("--robots", "robots.limit", *robots));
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
      << " m, r_a = " << s.robots.avoidance_radius << " m, " << to_string(s.robots.model) << ", bodies of radius "
      << s.robots.body_radius << " m\n";
  out << "  controller: " << to_string(s.controller.type) << ", k1..k4 = " << s.controller.k1 << ", "
      << s.controller.k2 << ", " << s.controller.k3 << ", " << s.controller.k4 << ", h = " << s.controller.h
      << " m, v_max = " << s.controller.v_max << " m/s\n";
  if (s.controller.type == ControllerType::Decentralized)
    out << "    sensing within " << s.controller.sensing_radius << " m, messages within " << s.controller.comm_radius
        << " m, " << s.controller.hop_steps << " step(s) a hop, " << s.controller.message_loss << " of them lost, N "
        << (s.controller.known_n ? "known" : "counted") << ", reports kept " << s.controller.report_lifetime << " s\n";
  if (s.controller.type == ControllerType::Plugin)
    out << "    plugin " << (s.controller.plugin ? s.controller.plugin->entry().name : "(not loaded)") << " from "
        << s.controller.plugin_path << "\n";
  out << "  simulation: " << s.simulation.duration << " s at dt = " << s.simulation.dt << " s (" << s.total_steps()
      << " steps), metrics every " << s.output.every << " steps\n";
  out << describe(safety_preflight(s), s);
  return out.str();
}

// The signal that stopped a run, for summary.json's stopped_by: none unless the run was stopped.
std::string stopped_by(RunOutcome outcome) {
  if (outcome != RunOutcome::Stopped) return "";
  return stop_signal != 0 ? signal_name(stop_signal) : "";
}

// One line of a run's totals; with the wall time if it is given.
void print_run(const Scene& scene, const State& state, double wall_seconds = -1.0) {
  std::printf("%s (%s): %d robots, %d exited by t = %.2f s; contacts robot-robot %ld, robot-wall %ld; "
              "min robot distance %.4f m, min wall distance %.4f m",
              scene.name.c_str(), to_string(scene.controller.type), scene.robot_count(), state.exited(), state.time,
              state.contacts_robot_robot, state.contacts_robot_wall, state.min_robot_distance, state.min_wall_distance);
  long breaches = 0, near = 0;
  for (EnvelopeKind kind : kEnvelopeKinds) {
    const EnvelopeTotals t = state.envelope.totals(kind);
    breaches += t.breaches;
    near += t.near_misses;
  }
  std::printf("; envelope breaches %ld, near misses %ld; stalls %ld", breaches, near, state.stalls.count());
  if (wall_seconds >= 0.0) std::printf("; %.3f s", wall_seconds);
  std::printf("\n");
}

bool trajectory_writer(const std::vector<const Scene*>& scenes, const TrajectoryModule*& module);

// "t = ... / ... s, N in the tube" on a terminal, at most every kProgressSeconds, cleared at the end.
class RunProgress : public RunObserver {
 public:
  RunProgress(double duration, bool terminal) : duration_(duration), terminal_(terminal) {}
  void stepped(std::vector<Take>& takes) override {
    if (!terminal_) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() <= kProgressSeconds) return;
    last_ = now;
    const State& s = takes.front().state;
    std::fprintf(stderr, "\r  t = %.2f / %.2f s, %zu in the tube", s.time, duration_, s.active.size());
  }
  void finished(std::vector<Take>&) override {
    if (terminal_) std::fprintf(stderr, "\r%60s\r", "");
  }

 private:
  double duration_;
  bool terminal_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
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
  const auto start = std::chrono::steady_clock::now();
  State state = initial_state(scene);
  StopOnSignal stop;
  RunProgress progress(scene.simulation.duration, !quiet && ::isatty(STDERR_FILENO));
  std::vector<RunObserver*> observers = {&files, &stop, &progress};
  std::unique_ptr<RunObserver> trajectory_file;
  if (trajectories) observers.push_back((trajectory_file = trajectories->open(scene, out_dir, 0)).get());
  const RunOutcome outcome = run(scene, state, observers);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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


// The render block's command-line flags; each becomes a --set render.FIELD=VALUE, so that the scene
// loader checks them as it checks the file.
struct RenderOptions {
  bool frames = false, no_video = false, no_plots = false;
  std::optional<std::string> layer, camera, labels, width, height, fps, samples;
  int progress_fd = -1;  // batch's children report "t duration" lines here

  void add_overrides(std::vector<Override>& o) const {
    const std::pair<const char*, const std::optional<std::string>*> fields[] = {
        {"layer", &layer}, {"camera", &camera}, {"labels", &labels}, {"width", &width},
        {"height", &height}, {"fps", &fps}, {"samples", &samples}};
    for (const auto& [name, value] : fields)
      if (*value) o.push_back(flag_override(std::string("--") + name, std::string("render.") + name, **value));
  }
  // The same flags again, for batch's children.
  void add_args(std::vector<std::string>& a) const {
    const std::pair<const char*, const std::optional<std::string>*> fields[] = {
        {"--layer", &layer}, {"--camera", &camera}, {"--labels", &labels}, {"--width", &width},
        {"--height", &height}, {"--fps", &fps}, {"--samples", &samples}};
    for (const auto& [flag, value] : fields)
      if (*value) a.insert(a.end(), {flag, **value});
  }
};

void add_render_options(CLI::App& cmd, RenderOptions& r) {
  cmd.add_flag("--frames", r.frames, "Also write every frame as DIR/frames/frame_NNNNN.png");
  cmd.add_flag("--no-video", r.no_video, "Write no DIR/video.mp4 (with --frames: PNG frames only, no ffmpeg needed)");
  cmd.add_flag("--no-plots", r.no_plots, "Make no plots in DIR/plots/");
  cmd.add_option("--layer", r.layer, "Density layer under the robots: density, error or none (render.layer)");
  cmd.add_option("--camera", r.camera, "fit: the whole tube; follow: the occupied region (render.camera)");
  cmd.add_option("--labels", r.labels, "ids: each robot's index at its centre (render.labels, default none)");
  cmd.add_option("--width", r.width, "Frame width [px], even (render.width, default 1280)");
  cmd.add_option("--height", r.height, "Frame height [px], even (render.height, default 720)");
  cmd.add_option("--fps", r.fps, "Frames per simulated second (render.fps, default 30)");
  cmd.add_option("--samples", r.samples, "Anti-aliasing samples per pixel: 1, 2, 4 or 8 (render.samples, default 4)");
}

// Prints "t = ..., ETA ..." on a terminal, or "t duration" lines to batch's progress pipe.
class RenderProgress : public RunObserver {
 public:
  RenderProgress(double duration, bool quiet, int fd)
      : duration_(duration), terminal_(!quiet && fd < 0 && ::isatty(STDERR_FILENO)), fd_(fd) {}
  void stepped(std::vector<Take>& takes) override {
    const double t = takes.front().state.time;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < kProgressSeconds && t < duration_) return;
    last_ = now;
    if (fd_ >= 0) {
      char line[64];
      const int n = std::snprintf(line, sizeof line, "%.6g %.6g\n", t, duration_);
      if (::write(fd_, line, static_cast<size_t>(n)) < 0) fd_ = -1;  // the batch has gone: carry on alone
    } else if (terminal_) {
      const double elapsed = std::chrono::duration<double>(now - start_).count();
      const double eta = t > 0 ? elapsed * (duration_ - t) / t : 0.0;
      std::fprintf(stderr, "\r  rendering t = %.2f / %.2f s, %3.0f%%, ETA %.0f s   ", t, duration_, 100.0 * t / duration_, eta);
    }
  }
  ~RenderProgress() {
    if (terminal_) std::fprintf(stderr, "\r%70s\r", "");
  }

 private:
  double duration_;
  bool terminal_;
  int fd_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

// Whether a video can be made: ffmpeg on PATH. Without it, PNG frames still work (with a warning);
// with neither, it is an error before any work.
bool want_video(const RenderOptions& r) {
  if (r.no_video) {
    if (!r.frames) throw std::invalid_argument("--no-video without --frames leaves nothing to render (use `run`)");
    return false;
  }
  if (find_program("ffmpeg")) return true;
  if (!r.frames)
    throw std::invalid_argument("ffmpeg is not on PATH, so no video can be written (apt-get install ffmpeg); "
                                "PNG frames need no ffmpeg: add --frames --no-video");
  std::fprintf(stderr, "tubeswarm: ffmpeg is not on PATH: no video.mp4, PNG frames only (apt-get install ffmpeg)\n");
  return false;
}


// The renderer module, loaded before any output is made; nullptr, having said why, if it cannot be.
const RendererModule* renderer() {
  try {
    return &load_renderer(std::filesystem::path(self_path()).parent_path().string());
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "tubeswarm: %s\n", e.what());
    return nullptr;
  }
}

// The trajectory writer if any of the scenes asks for trajectories.h5, loaded before any output is made;
// false, having said why, if it cannot be.
bool trajectory_writer(const std::vector<const Scene*>& scenes, const TrajectoryModule*& module) {
  module = nullptr;
  bool wanted = false;
  for (const Scene* s : scenes) wanted = wanted || s->output.trajectories;
  if (!wanted) return true;
  try {
    module = &load_trajectories(std::filesystem::path(self_path()).parent_path().string());
    return true;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "tubeswarm: %s\n", e.what());
    return false;
  }
}

// Records the takes into out_dir (video, frames), reporting progress; a rendering failure is reported and
// returns nullopt.
std::optional<RecordingReport> record_into(const RendererModule& module, const TrajectoryModule* trajectories,
                                           std::vector<Take>& takes, std::vector<std::unique_ptr<RunFiles>>& files,
                                           const RenderOptions& r, bool video, const std::string& out_dir, bool quiet) {
  namespace fs = std::filesystem;
  RecordingOptions options;
  if (video) options.video_path = (fs::path(out_dir) / "video.mp4").string();
  if (r.frames) {
    options.frames_dir = (fs::path(out_dir) / "frames").string();
    prepare_output_dir(options.frames_dir);
  }
  RenderProgress progress(takes.front().scene->simulation.duration, quiet, r.progress_fd);
  StopOnSignal stop;
  std::vector<RunObserver*> observers;
  for (const auto& f : files) observers.push_back(f.get());
  observers.insert(observers.end(), {&stop, &progress});
  std::vector<std::unique_ptr<RunObserver>> trajectory_files;
  if (trajectories)
    for (size_t k = 0; k < takes.size(); ++k) {
      const std::string dir = takes.size() == 1 ? out_dir : (std::filesystem::path(out_dir) / takes[k].label).string();
      trajectory_files.push_back(trajectories->open(*takes[k].scene, dir, k));
      observers.push_back(trajectory_files.back().get());
    }
  try {
    return module.record(takes, options, observers);
  } catch (const OutputWriteError&) {
    throw;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tubeswarm: rendering failed: %s\n", e.what());
    return std::nullopt;
  }
}

// The exit status and message of a finished recording.
int recording_status(const RecordingReport& report, const std::vector<Take>& takes, const std::string& out_dir) {
  for (const Take& t : takes)
    if (t.outcome == RunOutcome::Fault) {
      const State::Fault& f = t.state.fault;
      std::fprintf(stderr, "tubeswarm: %s (%s): the run stopped at step %ld in the %s stage: robot %d: %s; outputs in %s are "
                   "marked incomplete\n", t.scene->source.c_str(), t.label.c_str(), f.step, f.stage.c_str(), f.robot,
                   f.what.c_str(), out_dir.c_str());
      return kRuntimeFault;
    }
  if (report.stopped) {
    std::fprintf(stderr, "tubeswarm: stopped by %s at t = %g s after %ld frames; the video so far and the outputs in %s "
                 "are marked incomplete\n", stopped_by(RunOutcome::Stopped).c_str(), takes.front().state.time, report.frames, out_dir.c_str());
    return 128 + stop_signal;
  }
  return 0;
}

void print_recording(const RecordingReport& report, const std::string& out_dir, bool video, bool frames) {
  const double n = std::max<double>(1.0, static_cast<double>(report.frames));
  std::printf("rendered %ld frames of %dx%d at %d fps in %.1f s (per frame: render %.1f ms, readback %.1f ms, "
              "png %.1f ms, video %.1f ms)\n", report.frames, report.width, report.height, report.fps,
              report.wall_seconds, 1e3 * report.frame_times.render / n, 1e3 * report.frame_times.readback / n,
              1e3 * report.png_seconds / n, 1e3 * report.video_seconds / n);
  if (video) std::printf("wrote %s/video.mp4\n", out_dir.c_str());
  if (frames) std::printf("wrote %s/frames/frame_00000.png .. frame_%05ld.png\n", out_dir.c_str(), report.frames - 1);
}


int render_command(const SceneOptions& o, const RenderOptions& r, const std::string& out_dir, bool quiet) {
  std::vector<Override> overrides = o.all_overrides();
  r.add_overrides(overrides);
  const Scene scene = load_scene_shown(o.scene, overrides);
  const bool video = want_video(r);
  const RendererModule* module = renderer();
  const TrajectoryModule* trajectories = nullptr;
  if (!module || !trajectory_writer({&scene}, trajectories)) return 1;
  const OutputFolder folder(out_dir, expected_output_bytes(scene));
  if (!quiet) std::fputs(replaced_note(folder, out_dir).c_str(), stderr);
  std::vector<Take> takes;
  takes.push_back(start_take(scene));
  std::vector<std::unique_ptr<RunFiles>> files;
  files.push_back(std::make_unique<RunFiles>(out_dir));
  const auto report = record_into(*module, trajectories, takes, files, r, video, out_dir, quiet);
  if (!report) return 1;
  State& state = takes.front().state;
  files[0]->publish(scene, state, report->wall_seconds, takes.front().outcome == RunOutcome::Completed,
                    stopped_by(takes.front().outcome), module->render_json(*report));
  if (!quiet) {
    print_run(scene, state);
    print_recording(*report, out_dir, video, r.frames);
    std::printf("wrote %s/metrics.csv, contacts.csv, violations.csv, stalls.csv and summary.json\n", out_dir.c_str());
  }
  if (!r.no_plots) make_plots(out_dir + "/plots", {out_dir}, quiet);
  return recording_status(*report, takes, out_dir);
}

int compare_command(const SceneOptions& o, const RenderOptions& r, const std::string& out_dir, bool quiet) {
  std::vector<Override> overrides = o.all_overrides();
  r.add_overrides(overrides);
  std::vector<Override> flow = overrides, base = overrides;
  flow.push_back("controller.type=flow_adaptive");
  base.push_back("controller.type=baseline");
  const Scene flow_scene = load_scene_shown(o.scene, flow);
  const Scene base_scene = load_scene_shown(o.scene, base);
  const bool video = want_video(r);
  const RendererModule* module = renderer();
  const TrajectoryModule* trajectories = nullptr;
  if (!module || !trajectory_writer({&flow_scene, &base_scene}, trajectories)) return 1;
  const OutputFolder folder(out_dir, 2.0 * expected_output_bytes(flow_scene));
  if (!quiet) std::fputs(replaced_note(folder, out_dir).c_str(), stderr);
  const std::vector<std::pair<const Scene*, std::string>> runs = {{&flow_scene, "flow_adaptive"}, {&base_scene, "baseline"}};
  std::vector<Take> takes;
  std::vector<std::unique_ptr<RunFiles>> files;
  for (const auto& [scene, name] : runs) {
    prepare_output_dir(out_dir + "/" + name);  // cleared with the folder above
    takes.push_back(start_take(*scene, name));
    files.push_back(std::make_unique<RunFiles>(out_dir + "/" + name, files.size()));
  }
  const auto report = record_into(*module, trajectories, takes, files, r, video, out_dir, quiet);
  if (!report) return 1;
  for (size_t k = 0; k < takes.size(); ++k) {
    Take& t = takes[k];
    files[k]->publish(*t.scene, t.state, report->wall_seconds, t.outcome == RunOutcome::Completed, stopped_by(t.outcome),
                      module->render_json(*report));
    if (!quiet) print_run(*t.scene, t.state);
  }
  if (!quiet) {
    print_recording(*report, out_dir, video, r.frames);
    std::printf("wrote %s/flow_adaptive/ and %s/baseline/ (metrics.csv, summary.json)\n", out_dir.c_str(), out_dir.c_str());
  }
  if (!r.no_plots)
    make_plots(out_dir + "/plots", {out_dir + "/flow_adaptive=flow-adaptive", out_dir + "/baseline=baseline"}, quiet);
  return recording_status(*report, takes, out_dir);
}


// tubeswarm preview / validate --preview: the picture of a scene before it runs (render/preview.hpp).
int preview_command(const Scene& scene, const std::string& flag, const std::string& out, const PreviewOptions& given,
                    bool quiet) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (out.empty()) throw SceneError("command line (" + flag + ")", "", "expected the PNG file to write, got an empty path");
  if (const Entry e = entry_at(out); e == Entry::Link || e == Entry::Other)
    throw SceneError("command line (" + flag + " " + out + ")", "",
                     "is " + entry_words(e) + ": expected a PNG file to write (tubeswarm replaces only a regular file)");
  if (fs::is_directory(out, ec))
    throw SceneError("command line (" + flag + " " + out + ")", "", "is a folder: expected the PNG file to write, such as " + out + "/preview.png");
  const fs::path parent = fs::absolute(out).parent_path();
  if (!fs::is_directory(parent, ec))
    throw SceneError("command line (" + flag + " " + out + ")", "", "no folder " + parent.string() + " to write the PNG into");
  const RendererModule* module = renderer();
  if (!module) return 1;
  PreviewOptions o = given;
  o.path = out;
  const PreviewReport report = module->preview(scene, o);
  if (!quiet) std::printf("wrote %s (%dx%d px) in %.2f s\n", out.c_str(), o.width, o.height, report.seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  install_stop_handlers();
  if (::isatty(STDERR_FILENO)) progress_hook = print_load_progress;
  CLI::App app{
      "tubeswarm: robot swarms through virtual tubes under the flow-adaptive distribution controller\n"
      "(Zhang et al. 2025), on Box2D disc robots whose contacts check the controller's safety.",
      "tubeswarm"};
  app.set_version_flag("--version", "tubeswarm " TUBESWARM_VERSION);
  app.require_subcommand(1);

  SceneOptions run_opts;
  std::string out_dir;
  bool quiet = false;
  CLI::App* run_cmd = app.add_subcommand("run", "Run a scene; write DIR/metrics.csv and DIR/summary.json");
  add_scene_options(*run_cmd, run_opts);
  run_cmd->add_option("--out", out_dir, "Output folder (created if missing)")->required();
  run_cmd->add_option("--controller", run_opts.controller, "Override controller.type")
      ->check(one_of({"flow_adaptive", "baseline", "decentralized", "plugin"}));
  run_cmd->add_option("--duration", run_opts.duration, "Override simulation.duration [s]");
  run_cmd->add_flag("--quiet,-q", quiet, "Print nothing but errors");
  run_cmd->add_option("--threads", run_opts.threads, "Threads for the per-robot stages (0: every core; results do not depend on it)");

  SceneOptions bench_opts;
  std::optional<std::string> bench_steps, bench_robots, bench_repeat;
  CLI::App* bench_cmd = app.add_subcommand(
      "bench", "Time a scene without rendering; print one JSON object (stage times, Box2D alone, memory)");
  add_scene_options(*bench_cmd, bench_opts);
  bench_cmd->add_option("--steps", bench_steps, "Steps to time (default: the scene's whole duration)");
  bench_cmd->add_option("--threads", bench_opts.threads, "Threads for the per-robot stages (0: every core)");
  bench_cmd->add_option("--robots", bench_robots, "Keep only the scene's first N robots (robots.limit)");
  bench_cmd->add_option("--repeat", bench_repeat,
                        "Time the steps this many times, each from t = 0 (default 3): the JSON gives the median run "
                        "and the median, minimum and maximum of the times");

  SceneOptions render_opts;
  RenderOptions render_flags;
  std::string render_out;
  bool render_quiet = false;
  CLI::App* render_cmd = app.add_subcommand(
      "render", "Run a scene and render it: DIR/video.mp4 (H.264), DIR/frames/*.png with --frames, "
                "DIR/metrics.csv, DIR/summary.json, DIR/plots/*.png");
  add_scene_options(*render_cmd, render_opts);
  render_cmd->add_option("--out", render_out, "Output folder (created if missing)")->required();
  render_cmd->add_option("--controller", render_opts.controller, "Override controller.type")
      ->check(one_of({"flow_adaptive", "baseline", "decentralized", "plugin"}));
  render_cmd->add_option("--duration", render_opts.duration, "Override simulation.duration [s]");
  render_cmd->add_option("--threads", render_opts.threads, "Threads for the per-robot stages (0: every core)");
  add_render_options(*render_cmd, render_flags);
  render_cmd->add_flag("--quiet,-q", render_quiet, "Print nothing but errors");
  render_cmd->add_option("--progress-fd", render_flags.progress_fd, "Write 't duration' progress lines to this file descriptor")->check(whole_number_in(0, 1 << 20))
      ->group("");  // for batch's children

  SceneOptions compare_opts;
  RenderOptions compare_flags;
  std::string compare_out;
  bool compare_quiet = false;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare", "Run a scene under flow_adaptive and baseline side by side: DIR/video.mp4, "
                 "DIR/plots/amd_comparison.png, DIR/flow_adaptive/ and DIR/baseline/ (metrics.csv, summary.json)");
  add_scene_options(*compare_cmd, compare_opts);
  compare_cmd->add_option("--out", compare_out, "Output folder (created if missing)")->required();
  compare_cmd->add_option("--duration", compare_opts.duration, "Override simulation.duration [s]");
  add_render_options(*compare_cmd, compare_flags);
  compare_cmd->add_flag("--quiet,-q", compare_quiet, "Print nothing but errors");

  BatchOptions batch;
  RenderOptions batch_flags;
  std::vector<std::string> batch_overrides;
  std::optional<std::string> batch_duration;
  CLI::App* batch_cmd = app.add_subcommand(
      "batch", "Render many scenes in parallel, each into DIR/<scene>/ as `render` does; a progress bar, then a "
               "table (also DIR/batch.csv); exit status 1 if any scene failed");
  batch_cmd->add_option("scenes", batch.scenes, "Scene files (YAML)")->required();
  batch_cmd->add_option("--out", batch.out_dir, "Output folder (created if missing)")->required();
  batch_cmd->add_option("--jobs,-j", batch.jobs, "Scenes rendered at once (default: one per core)")->check(whole_number_in(1, 64));
  batch_cmd->add_option("--set", batch_overrides, "Override a field of every scene (repeatable)")->type_name("PATH=VALUE");
  batch_cmd->add_option("--duration", batch_duration, "Override simulation.duration [s] of every scene");
  add_render_options(*batch_cmd, batch_flags);
  batch_cmd->add_flag("--quiet,-q", batch.quiet, "Print only the table and errors");
  batch_cmd->add_option("--executor", batch.executor, "local: processes on this machine (default); slurm: a job array, "
                        "one task per scene (the folder must be shared by the nodes)")
      ->check(one_of({"local", "slurm"}));
  batch_cmd->add_option("--slurm-opt", batch.slurm_options, "slurm: an sbatch option for every task (repeatable)")
      ->type_name("KEY=VALUE");

  SweepOptions sweep;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "Run a sweep spec (a grid and random points of scene fields, repetitions with their own seeds) "
               "locally or on Slurm: DIR/sweep.json, DIR/runs/<id>/, DIR/runs.csv, DIR/points.csv, DIR/plots/, "
               "DIR/report.md (docs/sweeps.md). The same command again resumes it; exit status 1 if a run failed");
  sweep_cmd->add_option("spec", sweep.spec, "Sweep spec (YAML); see docs/sweeps.md")->required();
  sweep_cmd->add_option("--out", sweep.out_dir, "Output folder (created if missing; an earlier sweep's is resumed)")->required();
  sweep_cmd->add_option("--executor", sweep.executor, "local: processes on this machine (default); slurm: a job array")
      ->check(one_of({"local", "slurm"}));
  sweep_cmd->add_option("--jobs,-j", sweep.jobs, "local: runs at once (default: one per core)")->check(whole_number_in(1, 256));
  sweep_cmd->add_option("--render", sweep.render, "none (default), worst: render each point's worst run, all: every run")
      ->check(one_of({"none", "worst", "all"}));
  sweep_cmd->add_option("--retry", sweep.retry, "Run a failed run again up to N times (default 0)")->check(whole_number_in(0, 100));
  sweep_cmd->add_option("--runs-per-task", sweep.runs_per_task,
                        "slurm: runs per array task (default: about a minute's worth, from 20 timed steps)")
      ->check(whole_number_in(1, 100000));
  sweep_cmd->add_option("--slurm-opt", sweep.slurm_options,
                        "slurm: an sbatch option for every task, e.g. partition=short, time=00:30:00, account=lab, mem=2G "
                        "(repeatable)")->type_name("KEY=VALUE");
  sweep_cmd->add_flag("--dry-run", sweep.dry_run, "Print the manifest (and, for slurm, the sbatch script); run nothing");
  sweep_cmd->add_flag("--quiet,-q", sweep.quiet, "Print only errors");
  std::string task_dir;
  int task_submission = 0, task_number = 0;
  CLI::App* task_cmd = app.add_subcommand("sweep-task", "One Slurm array task of a sweep (the sbatch script runs it)");
  task_cmd->group("");
  task_cmd->add_option("dir", task_dir)->required();
  task_cmd->add_option("submission", task_submission)->required()->check(whole_number_in(0, 1 << 20));
  task_cmd->add_option("task", task_number)->required()->check(whole_number_in(0, 1 << 20));

  SceneOptions validate_opts;
  std::string validate_preview;
  CLI::App* validate_cmd = app.add_subcommand("validate", "Load and check a scene; describe it, or say what is wrong");
  add_scene_options(*validate_cmd, validate_opts);
  validate_cmd->add_option("--preview", validate_preview, "After the checks, draw the scene's preview into this PNG (as `preview`)");
  bool validate_no_plugins = false;
  validate_cmd->add_flag("--no-plugins", validate_no_plugins,
                         "Check a plugin scene without loading its controller.plugin library: a plugin is code, and "
                         "loading it runs it (docs/reliability.md)");

  SceneOptions preview_opts;
  std::string preview_out;
  bool preview_quiet = false;
  PreviewOptions preview_flags;
  CLI::App* preview_cmd = app.add_subcommand(
      "preview", "Draw one PNG of what a scene will run, without running it: the tube, walls, curve, narrow sections, "
                 "entrance and exit, the robots at t = 0, a plot of r_u(l) and r_d(l) with r_s and 2 r_s, "
                 "Assumption 1's margin and the safety preflight's findings");
  add_scene_options(*preview_cmd, preview_opts);
  preview_cmd->add_option("--out", preview_out, "The PNG file to write")->required();
  preview_cmd->add_flag("--labels", preview_flags.labels, "Each robot's id at its centre");
  preview_cmd->add_option("--width", preview_flags.width, "Picture width [px] (default 1600)")
      ->check(whole_number_in(kMinFrameSize, kMaxFrameWidth));
  preview_cmd->add_option("--height", preview_flags.height, "Picture height [px] (default 1000)")
      ->check(whole_number_in(kMinFrameSize, kMaxFrameHeight));
  preview_cmd->add_flag("--quiet,-q", preview_quiet, "Print nothing but errors");

  if (argc > 1 && argv[1][0] != '-') {  // name an unknown command, rather than CLI11's "A subcommand is required"
    const std::string command = argv[1];
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->get_name() == command;
    if (!known) {
      std::cerr << "tubeswarm: unknown command '" << command << "'; the commands are run, render, compare, batch, sweep, validate, preview and bench "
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
    // As other bad input is worded: "command line (--jobs): expected ...", with where --help is.
    std::string what = e.what();
    std::string flag;
    if (what.rfind("--", 0) == 0 && what.find(": ") != std::string::npos) {
      flag = what.substr(0, what.find(": "));
      what = what.substr(flag.size() + 2);
    }
    if (what.rfind(": ", 0) == 0) what.erase(0, 2);  // a hidden option's empty name
    const std::string unexpected = "The following argument was not expected: ";
    if (what.rfind(unexpected, 0) == 0) what = "unknown option or extra argument '" + what.substr(unexpected.size()) + "'";
    std::string command = "tubeswarm";
    for (const CLI::App* sub : app.get_subcommands()) command += " " + sub->get_name();
    std::cerr << "tubeswarm: command line" << (flag.empty() ? "" : " (" + flag + ")") << ": " << what << " ("
              << command << " --help)\n";
    return kBadInput;
  }

  bench_opts.robots = bench_robots;
  try {
    if (*run_cmd) return run_command(run_opts, out_dir, quiet);
    if (*render_cmd) return render_command(render_opts, render_flags, render_out, render_quiet);
    if (*compare_cmd) return compare_command(compare_opts, compare_flags, compare_out, compare_quiet);
    if (*batch_cmd) {
      // Each child `tubeswarm render` gets the same flags; it checks them (and its scene) itself.
      std::vector<std::string>& a = batch.render_args;
      for (const std::string& o : batch_overrides) a.insert(a.end(), {"--set", o});
      if (batch_duration) a.insert(a.end(), {"--duration", *batch_duration});
      if (batch_flags.frames) a.push_back("--frames");
      if (batch_flags.no_video) a.push_back("--no-video");
      if (batch_flags.no_plots) a.push_back("--no-plots");
      batch_flags.add_args(a);
      return run_batch(batch);
    }
    if (*bench_cmd) {
      const long steps = bench_steps ? whole_number("--steps", *bench_steps, 1, kMaxBenchSteps) : 0;
      const long repeats = bench_repeat ? whole_number("--repeat", *bench_repeat, 1, kMaxBenchRepeats) : 3;
      const Scene scene = load_scene_shown(bench_opts.scene, bench_opts.all_overrides());
      if (const double bytes = bench_memory_bytes(scene, steps); bytes > kMaxBenchBytes)
        throw SceneError(bench_steps ? "command line (--steps " + *bench_steps + ")" : scene.source, "",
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
    if (*sweep_cmd) return run_sweep(sweep);
    if (*task_cmd) return run_sweep_task(task_dir, task_submission, task_number);
    if (*validate_cmd) {
      SceneLimits limits;
      limits.load_plugins = !validate_no_plugins;
      const Scene scene = load_scene_shown(validate_opts.scene, validate_opts.all_overrides(), limits);
      std::cout << describe(scene) << std::flush;
      if (validate_no_plugins && scene.controller.type == ControllerType::Plugin)
        std::cout << "  controller.plugin " << scene.controller.plugin_path << " was not loaded (--no-plugins): its own "
                  << "checks of the scene did not run\n";
      if (!validate_preview.empty()) return preview_command(scene, "--preview", validate_preview, PreviewOptions{}, false);
      return 0;
    }
    if (*preview_cmd) {
      const Scene scene = load_scene_shown(preview_opts.scene, preview_opts.all_overrides());
      return preview_command(scene, "--out", preview_out, preview_flags, preview_quiet);
    }
  } catch (const SceneError& e) {
    std::cerr << "tubeswarm: " << e.what() << "\n";
    return kBadInput;
  } catch (const OutputWriteError& e) {
    std::cerr << "tubeswarm: " << e.what() << "; the run's files were taken back, nothing was published\n";
    return kOutputFailed;
  } catch (const Interrupted& e) {
    std::cerr << "tubeswarm: " << e.what() << "; nothing was written\n";
    return 128 + stop_signal;
  } catch (const std::exception& e) {
    std::cerr << "tubeswarm: " << e.what() << "\n";
    return kBadInput;
  }
  return 0;
}
