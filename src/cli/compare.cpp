// tubeswarm compare: one scene under flow_adaptive and baseline, side by side in one video.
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

const bool registered_compare = register_command({4, true, [](CLI::App& app) {
  auto f = std::make_shared<RecordingFlags>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Run a scene under flow_adaptive and baseline side by side: DIR/video.mp4, "
                 "DIR/plots/amd_comparison.png, DIR/flow_adaptive/ and DIR/baseline/ (metrics.csv, summary.json)");
  add_recording_flags(*cmd, *f, false);
  return std::pair{cmd, CommandAction([f] { return compare_command(f->scene, f->render, f->out, f->quiet); })};
}});

}  // namespace

}  // namespace tubeswarm::cli
