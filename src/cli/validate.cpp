// tubeswarm validate: a scene loaded and checked; described, or what is wrong with it said.
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "cli/command.hpp"
#include "cli/commands.hpp"
#include "cli/flags.hpp"
#include "cli/preview.hpp"
#include "engine/controllers/plugin.hpp"
#include "engine/robot_model.hpp"
#include "load/preflight.hpp"

namespace tubeswarm::cli {

namespace {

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

struct ValidateFlags {
  SceneOptions scene;
  std::string preview;
  bool no_plugins = false;
};

int validate_command(const ValidateFlags& f) {
  SceneLimits limits;
  limits.load_plugins = !f.no_plugins;
  const Scene scene = load_scene_shown(f.scene.scene, f.scene.all_overrides(), limits);
  std::cout << describe(scene) << std::flush;
  if (f.no_plugins && scene.controller.type == ControllerType::Plugin)
    std::cout << "  controller.plugin " << scene.controller.plugin_path << " was not loaded (--no-plugins): its own "
              << "checks of the scene did not run\n";
  if (!f.preview.empty()) return preview_command(scene, "--preview", f.preview, PreviewOptions{}, false);
  return 0;
}

const bool registered = register_command({8, true, [](CLI::App& app) {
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
