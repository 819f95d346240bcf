#include "cli/preview.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "base/file_system.hpp"
#include "cli/command.hpp"
#include "cli/flags.hpp"
#include "load/scene_error.hpp"
#include "render/renderer_module.hpp"

namespace tubeswarm::cli {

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

namespace {

struct PreviewFlags {
  SceneOptions scene;
  std::string out;
  bool quiet = false;
  PreviewOptions picture;
};

const bool registered_preview = register_command({9, true, [](CLI::App& app) {
  auto f = std::make_shared<PreviewFlags>();
  CLI::App* cmd = app.add_subcommand(
      "preview", "Draw one PNG of what a scene will run, without running it: the tube, walls, curve, narrow sections, "
                 "entrance and exit, the robots at t = 0, a plot of r_u(l) and r_d(l) with r_s and 2 r_s, "
                 "Assumption 1's margin and the safety preflight's findings");
  add_scene_options(*cmd, f->scene);
  cmd->add_option("--out", f->out, "The PNG file to write")->required();
  cmd->add_flag("--labels", f->picture.labels, "Each robot's id at its centre");
  cmd->add_option("--width", f->picture.width, "Picture width [px] (default 1600)")
      ->check(whole_number_in(kMinFrameSize, kMaxFrameWidth));
  cmd->add_option("--height", f->picture.height, "Picture height [px] (default 1000)")
      ->check(whole_number_in(kMinFrameSize, kMaxFrameHeight));
  cmd->add_flag("--quiet,-q", f->quiet, "Print nothing but errors");
  return std::pair{cmd, CommandAction([f] {
    const Scene scene = load_scene_shown(f->scene.scene, f->scene.all_overrides());
    return preview_command(scene, "--out", f->out, f->picture, f->quiet);
  })};
}});

}  // namespace

}  // namespace tubeswarm::cli
