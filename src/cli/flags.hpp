// What the commands' flags share: whole numbers and choices checked in the words scene errors use, the scene
// flags (scene, --set, --controller, --duration, --threads), the render flags as one table, and the
// loading, module and summary helpers of the commands that run a scene.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/scene.hpp"
#include "load/scene_loader.hpp"
#include "load/scene_override.hpp"
#include "run/observer.hpp"

namespace tubeswarm {
struct RendererModule;
struct TrajectoryModule;
}  // namespace tubeswarm

namespace tubeswarm::cli {

inline constexpr double kProgressSeconds = 0.5;  // [s] between progress updates on a terminal
inline constexpr int kProgressBarWidth = 30;  // [characters] of the progress bars of batch and sweep

// A whole number given to a flag, from lo to hi; a located SceneError otherwise.
long whole_number(const std::string& flag, const std::string& text, long lo, long hi);
// The same check as a CLI11 validator (CLI11's own say "Value 0 not in range 1 to 64"); CLI11 prefixes
// the flag, and main() words the whole as "command line (--flag): ...".
CLI::Validator whole_number_in(long lo, long hi);
CLI::Validator one_of(const std::vector<std::string>& choices);

// A flag that sets a scene field becomes an override the scene loader checks as it checks the file, and
// names as the flag: "--width -2" is refused as render.width would be, never dropped.
Override flag_override(const std::string& flag, const std::string& path, const std::string& value);

// The scene and the flags that set its fields.
struct SceneOptions {
  std::string scene;
  std::vector<std::string> overrides;
  std::string controller;
  std::optional<std::string> duration, threads, robots;  // robots: bench's --robots

  std::vector<Override> all_overrides() const;
};
// The scene argument and --set.
void add_scene_options(CLI::App& cmd, SceneOptions& o);
// --controller (one of the built-in controllers' names), --duration, --threads.
void add_controller_flag(CLI::App& cmd, SceneOptions& o);
void add_duration_flag(CLI::App& cmd, SceneOptions& o, const std::string& help = "Override simulation.duration [s]");
void add_threads_flag(CLI::App& cmd, SceneOptions& o, const std::string& help);

// --slurm-patience SECONDS of sweep and batch: how long squeue may fail before the command stops following
// its Slurm job (ExecutorOptions::squeue_patience_seconds).
void add_slurm_patience_flag(CLI::App& cmd, long& seconds);

// The flags of the render block, one table: each is a --FLAG VALUE that becomes --set render.FIELD=VALUE
// (checked by the scene loader as the file is), is passed on to a batch's renders, and has its help.
struct RenderFlag {
  const char* field;  // render.FIELD, and the flag --FIELD
  const char* help;
};
inline constexpr RenderFlag kRenderFlags[] = {
    {"layer", "Density layer under the robots: density, error or none (render.layer)"},
    {"camera", "fit: the whole tube; follow: the occupied region (render.camera)"},
    {"labels", "ids: each robot's index at its centre (render.labels, default none)"},
    {"width", "Frame width [px], even (render.width, default 1280)"},
    {"height", "Frame height [px], even (render.height, default 720)"},
    {"fps", "Frames per simulated second (render.fps, default 30)"},
    {"samples", "Anti-aliasing samples per pixel: 1, 2, 4 or 8 (render.samples, default 1: the shaders anti-alias edges)"},
};

struct RenderOptions {
  bool frames = false, no_video = false, no_plots = false;
  std::array<std::optional<std::string>, std::size(kRenderFlags)> values;  // by kRenderFlags' order
  int progress_fd = -1;  // batch's renders report "t duration" lines here
  double from = 0.0, to = INFINITY;  // [s] render's --from and --to, checked: the frames' window of time

  void add_overrides(std::vector<Override>& o) const;  // --set render.FIELD=VALUE, for the scene loader
  void add_args(std::vector<std::string>& a) const;    // the flags again, for a batch's renders
};
void add_render_options(CLI::App& cmd, RenderOptions& r);

// load_scene, with its progress on a terminal ("placing robots at random: 12345 / 1000000"), the line cleared after.
void show_load_progress();
Scene load_scene_shown(const std::string& path, const std::vector<Override>& overrides, const SceneLimits& limits = {});

// The signal that stopped a run, for summary.json's stopped_by: none unless the run was stopped.
std::string stopped_by(RunOutcome outcome);
// One line of a run's totals; with the wall time if it is given.
void print_run(const Scene& scene, const State& state, double wall_seconds = -1.0);

// The renderer module, loaded before any output is made; nullptr, having said why, if it cannot be.
const RendererModule* renderer();
// The trajectory writer if any of the scenes asks for trajectories.h5, loaded before any output is made;
// false, having said why, if it cannot be.
bool trajectory_writer(const std::vector<const Scene*>& scenes, const TrajectoryModule*& module);

}  // namespace tubeswarm::cli
