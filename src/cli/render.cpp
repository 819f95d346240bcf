// tubeswarm render: a scene run and rendered: video.mp4 (and frames), the run's files, plots.
#include <cstdio>
#include <memory>

#include "cli/command.hpp"
#include "cli/commands.hpp"
#include "cli/flags.hpp"
#include "cli/recording.hpp"
#include "engine/simulation.hpp"
#include "run/output.hpp"
#include "run/run.hpp"

namespace tubeswarm::cli {

namespace {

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

const bool registered = register_command({3, true, [](CLI::App& app) {
  auto f = std::make_shared<RecordingFlags>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Run a scene and render it: DIR/video.mp4 (H.264), DIR/frames/*.png with --frames, "
                "DIR/metrics.csv, DIR/summary.json, DIR/plots/*.png");
  add_recording_flags(*cmd, *f, true);
  cmd->add_option("--progress-fd", f->render.progress_fd, "Write 't duration' progress lines to this file descriptor")
      ->check(whole_number_in(0, 1 << 20))
      ->group("");  // for batch's renders
  return std::pair{cmd, CommandAction([f] { return render_command(f->scene, f->render, f->out, f->quiet); })};
}});

}  // namespace

}  // namespace tubeswarm::cli
