// controller.type: plugin: a user's controller from a shared library built against controller_api.hpp
// (docs/controllers.md). The scene loader loads and checks the library; each run creates its controller.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "engine/controller_api.hpp"
#include "engine/scene.hpp"

namespace tubeswarm {

// Why a library cannot serve: missing, not a library, no entry point, another API version, a refusal.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class PluginLibrary {
 public:
  // dlopen's `path` and checks its entry point (kPluginEntry) and API version; throws PluginError.
  static std::shared_ptr<const PluginLibrary> load(const std::string& path);
  // Whether this process has loaded plugin code: dlclose need not unload it (a library with unique symbols
  // stays), so its statics, threads or handlers could reach a later run of the same process. A sweep's
  // worker of several runs starts no other run after one that loaded a plugin.
  static bool loaded_in_this_process();
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const api::ControllerPlugin& entry() const { return *entry_; }
  const std::string& path() const { return path_; }

 private:
  PluginLibrary() = default;
  void* handle_ = nullptr;
  const api::ControllerPlugin* entry_ = nullptr;
  std::string path_;
};

// The scene's constants and controller.params as the seam passes them. The names point into the scene.
struct PluginConfig {
  api::ControllerConfig config;
  std::vector<const char*> names;
  std::vector<double> values;
};
void fill_controller_config(const Scene& scene, PluginConfig& out);

// The scene's plugin controller, or PluginError with the plugin's own reason when it refuses the scene.
std::unique_ptr<api::Controller> make_plugin_controller(const Scene& scene);

}  // namespace tubeswarm
