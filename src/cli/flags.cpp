#include "cli/flags.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "base/interrupt.hpp"
#include "base/stopwatch.hpp"
#include "cli/commands.hpp"
#include "load/scene_error.hpp"
#include "load/yaml_reader.hpp"  // printable()
#include "render/renderer_module.hpp"
#include "sweep/executor.hpp"
#include "trajectories/trajectory_module.hpp"

namespace tubeswarm::cli {

namespace {

std::optional<long> parse_whole(const std::string& text, long lo, long hi) {
  long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi) return std::nullopt;
  return v;
}

std::string expected_whole(long lo, long hi, const std::string& text) {
  return "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + text + "'";
}

bool load_progress_shown = false;

void print_load_progress(const char* doing, long done, long total) {
  static Clock::time_point last = Clock::now();
  if (seconds_since(last) < kProgressSeconds) return;
  last = Clock::now();
  load_progress_shown = true;
  std::fprintf(stderr, "\r  %s: %ld / %ld   ", doing, done, total);
}

}  // namespace

long whole_number(const std::string& flag, const std::string& text, long lo, long hi) {
  if (const std::optional<long> v = parse_whole(text, lo, hi)) return *v;
  throw SceneError("command line (" + flag + " " + text + ")", "", expected_whole(lo, hi, text));
}

CLI::Validator whole_number_in(long lo, long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string { return parse_whole(text, lo, hi) ? "" : expected_whole(lo, hi, text); },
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

Override flag_override(const std::string& flag, const std::string& path, const std::string& value) {
  return {path + "=" + value, flag + " " + value};
}

std::vector<Override> SceneOptions::all_overrides() const {
  std::vector<Override> all;
  if (!controller.empty()) all.push_back(flag_override("--controller", "controller.type", controller));
  if (duration) all.push_back(flag_override("--duration", "simulation.duration", *duration));
  if (threads) all.push_back(flag_override("--threads", "simulation.threads", *threads));
  if (robots) all.push_back(flag_override("--robots", "robots.limit", *robots));
  all.insert(all.end(), overrides.begin(), overrides.end());
  return all;
}

void add_scene_options(CLI::App& cmd, SceneOptions& o) {
  cmd.add_option("scene", o.scene, "Scene file (YAML); see docs/scene-format.md")->required();
  cmd.add_option("--set", o.overrides,
                 "Override a scene field, e.g. --set controller.k4=2 or --set robots.placement.0.grid.rows=3 "
                 "(repeatable; the value is YAML)")
      ->type_name("PATH=VALUE");
}

void add_controller_flag(CLI::App& cmd, SceneOptions& o) {
  // Not python: a Python controller is a function, which only a Python caller can give (docs/python.md).
  std::vector<std::string> names = controller_names();
  std::erase(names, std::string(to_string(ControllerType::Python)));
  cmd.add_option("--controller", o.controller, "Override controller.type")->check(one_of(names));
}

void add_duration_flag(CLI::App& cmd, SceneOptions& o, const std::string& help) {
  cmd.add_option("--duration", o.duration, help);
}

void add_threads_flag(CLI::App& cmd, SceneOptions& o, const std::string& help) {
  cmd.add_option("--threads", o.threads, help);
}

void add_slurm_patience_flag(CLI::App& cmd, long& seconds) {
  cmd.add_option("--slurm-patience", seconds,
                 "slurm: seconds squeue may fail (a controller restarting) before the command stops following its "
                 "job, which may still run; the same command again collects it (default " +
                     std::to_string(kSqueuePatienceSeconds) + ")")
      ->type_name("SECONDS")
      ->check(whole_number_in(1, 86400));
}

void RenderOptions::add_overrides(std::vector<Override>& o) const {
  for (size_t k = 0; k < std::size(kRenderFlags); ++k)
    if (values[k])
      o.push_back(flag_override(std::string("--") + kRenderFlags[k].field, std::string("render.") + kRenderFlags[k].field, *values[k]));
}

void RenderOptions::add_args(std::vector<std::string>& a) const {
  for (size_t k = 0; k < std::size(kRenderFlags); ++k)
    if (values[k]) a.insert(a.end(), {std::string("--") + kRenderFlags[k].field, *values[k]});
}

void add_render_options(CLI::App& cmd, RenderOptions& r) {
  cmd.add_flag("--frames", r.frames, "Also write every frame as DIR/frames/frame_NNNNN.png");
  cmd.add_flag("--no-video", r.no_video, "Write no DIR/video.mp4 (with --frames: PNG frames only, no ffmpeg needed)");
  cmd.add_flag("--no-plots", r.no_plots, "Make no plots in DIR/plots/");
  for (size_t k = 0; k < std::size(kRenderFlags); ++k)
    cmd.add_option(std::string("--") + kRenderFlags[k].field, r.values[k], kRenderFlags[k].help);
}

std::string duration_text(double seconds) {
  char text[32];
  const long s = std::lround(seconds);
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh %02ldm", s / 3600, s / 60 % 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%ldm %02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

void refuse_slurm_options(const std::vector<std::string>& options, const std::string& dir) {
  if (const auto problem = check_slurm_options(options, dir))
    throw SceneError("command line (" + problem->flag + " " + printable(problem->value) + ")", "", problem->expected);
}

void show_load_progress() { progress_hook = print_load_progress; }

Scene load_scene_shown(const std::string& path, const std::vector<Override>& overrides, const SceneLimits& limits) {
  struct Clear {
    ~Clear() {
      if (load_progress_shown) std::fprintf(stderr, "\r%70s\r", "");
      load_progress_shown = false;
    }
  } clear;
  return load_scene(path, overrides, limits);
}

std::string stopped_by(RunOutcome outcome) {
  if (outcome != RunOutcome::Stopped) return "";
  return stop_signal != 0 ? signal_name(stop_signal) : "";
}

void print_run(const Scene& scene, const State& state, double wall_seconds) {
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

const RendererModule* renderer() {
  try {
    return &load_renderer(std::filesystem::path(self_path()).parent_path().string());
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "tubeswarm: %s\n", e.what());
    return nullptr;
  }
}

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

}  // namespace tubeswarm::cli
