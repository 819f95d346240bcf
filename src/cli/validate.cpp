// tubeswarm validate: a scene loaded and checked; described, or what is wrong with it said.
#include <iostream>
#include <memory>
#include <string>

#include "cli/command.hpp"
#include "cli/commands.hpp"
#include "cli/flags.hpp"
#include "cli/preview.hpp"
#include "load/preflight.hpp"

namespace tubeswarm::cli {

namespace {

struct ValidateFlags {
  SceneOptions scene;
  std::string preview;
  bool no_plugins = false;
};

int validate_command(const ValidateFlags& f) {
  SceneLimits limits;
  limits.load_plugins = !f.no_plugins;
  const Scene scene = load_scene_shown(f.scene.scene, f.scene.all_overrides(), limits);
  std::cout << describe_scene(scene) << std::flush;
  if (f.no_plugins && scene.controller.type == ControllerType::Plugin)
    std::cout << "  controller.plugin " << scene.controller.plugin_path << " was not loaded (--no-plugins): its own "
              << "checks of the scene did not run\n";
  if (!f.preview.empty()) return preview_command(scene, "--preview", f.preview, PreviewOptions{}, false);
  return 0;
}

const bool registered_validate = register_command({8, true, [](CLI::App& app) {
  auto f = std::make_shared<ValidateFlags>();
  CLI::App* cmd = app.add_subcommand("validate", "Load and check a scene; describe it, or say what is wrong");
  add_scene_options(*cmd, f->scene);
  cmd->add_option("--preview", f->preview, "After the checks, draw the scene's preview into this PNG (as `preview`)");
  cmd->add_flag("--no-plugins", f->no_plugins,
                "Check a plugin scene without loading its controller.plugin library: a plugin is code, and "
                "loading it runs it (docs/reliability.md)");
  return std::pair{cmd, CommandAction([f] { return validate_command(*f); })};
}});

}  // namespace

}  // namespace tubeswarm::cli
