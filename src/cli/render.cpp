// tubeswarm render: a scene run and rendered: video.mp4 (and frames), the run's files, plots.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "cli/command.hpp"
#include "cli/commands.hpp"
#include "cli/flags.hpp"
#include "cli/recording.hpp"
#include "engine/simulation.hpp"
#include "load/scene_error.hpp"
#include "run/output.hpp"
#include "run/run.hpp"

namespace tubeswarm::cli {

namespace {

// render's flags: those of a recording, and the window of time whose frames are written.
struct RenderFlags : RecordingFlags {
  std::optional<std::string> from, to;
};

std::string shown(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// A time given to --from or --to [s]: a finite number from 0 to the run's duration; a SceneError naming the
// option otherwise.
double window_time(const std::string& flag, const std::string& text, double duration) {
  double t = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), t);
  const std::string expected = "expected a time in seconds from 0 to the run's duration, " + shown(duration) + " s";
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(t))
    throw SceneError("command line (" + flag + " " + text + ")", "", expected + ", got '" + text + "', not a number");
  if (t < 0.0 || t > duration)
    throw SceneError("command line (" + flag + " " + text + ")", "", expected + ", got " + text);
  return t;
}

// --from and --to checked against the loaded scene, before any output exists: the window must hold a frame.
void set_frame_window(const RenderFlags& f, const Scene& scene, RenderOptions& r) {
  const double duration = scene.simulation.duration;
  r.from = f.from ? window_time("--from", *f.from, duration) : 0.0;
  r.to = f.to ? window_time("--to", *f.to, duration) : duration;
  const std::string both = (f.from ? "--from " + *f.from : std::string()) + (f.from && f.to ? " " : "") +
                           (f.to ? "--to " + *f.to : std::string());
  if (!(r.to > r.from))
    throw SceneError("command line (" + both + ")", "",
                     f.to ? "expected --to after --from (" + shown(r.from) + " s), got " + *f.to
                          : "expected --from before the run's end, " + shown(duration) + " s, got " + *f.from);
  const FrameRange frames = frames_between(duration, scene.render.fps, r.from, r.to);
  if (frames.count() == 0)
    throw SceneError("command line (" + both + ")", "",
                     "the window holds no frame: at " + std::to_string(scene.render.fps) +
                         " fps frames fall every " + shown(1.0 / scene.render.fps) + " s");
}

int render_command(const RenderFlags& f) {
  const SceneOptions& o = f.scene;
  RenderOptions r = f.render;
  const std::string& out_dir = f.out;
  const bool quiet = f.quiet;
  std::vector<Override> overrides = o.all_overrides();
  r.add_overrides(overrides);
  const Scene scene = load_scene_shown(o.scene, overrides);
  set_frame_window(f, scene, r);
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

const bool registered_render = register_command({3, true, [](CLI::App& app) {
  auto f = std::make_shared<RenderFlags>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Run a scene and render it: DIR/video.mp4 (H.264), DIR/frames/*.png with --frames, "
                "DIR/metrics.csv, DIR/summary.json, DIR/plots/*.png");
  add_recording_flags(*cmd, *f, true);
  cmd->add_option("--progress-fd", f->render.progress_fd, "Write 't duration' progress lines to this file descriptor")
      ->check(whole_number_in(0, 1 << 20))
      ->group("");  // for batch's renders
  cmd->add_option("--from", f->from,
                  "Write frames (and video) from this simulated time [s] on; the run still starts at 0 and its "
                  "files are the whole run's (default 0)");
  cmd->add_option("--to", f->to, "Write frames up to this simulated time [s], after --from, at most the duration "
                                 "(default: the duration)");
  return std::pair{cmd, CommandAction([f] { return render_command(*f); })};
}});

}  // namespace

}  // namespace tubeswarm::cli
