#include "engine/controllers/plugin.hpp"

#include <atomic>

#include <dlfcn.h>

#include <filesystem>

namespace tubeswarm {

namespace {

// The plugin's controller, destroyed by the plugin that made it and keeping its library loaded till then.
class PluginController final : public api::Controller {
 public:
  PluginController(std::shared_ptr<const PluginLibrary> library, api::Controller* made)
      : library_(std::move(library)), made_(made) {}
  ~PluginController() override {
    try {
      library_->entry().destroy(made_);
    } catch (...) {  // a destructor cannot fail; what the plugin leaks is its own
    }
  }
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;

  api::Needs needs() const override {
    try {
      return made_->needs();
    } catch (const std::exception& e) {
      throw PluginError(std::string(library_->entry().name) + " threw in needs(): " + e.what());
    } catch (...) {
      throw PluginError(std::string(library_->entry().name) + " threw in needs() something that is not a std::exception");
    }
  }
  void control(const api::StepInput& in, api::StepOutput& out) override { made_->control(in, out); }

 private:
  std::shared_ptr<const PluginLibrary> library_;
  api::Controller* made_;
};

}  // namespace

namespace {
std::atomic<bool> any_loaded{false};  // of the process, not of a scene: what dlopen leaves behind is
}

bool PluginLibrary::loaded_in_this_process() { return any_loaded.load(); }

std::shared_ptr<const PluginLibrary> PluginLibrary::load(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw PluginError("no such file: " + path + " (expected a shared library built against src/engine/controller_api.hpp)");
  if (!std::filesystem::is_regular_file(path, ec))
    throw PluginError(path + " is not a file (expected a shared library built against src/engine/controller_api.hpp)");
  // RTLD_LOCAL: two plugins may define the same names without meeting.
  void* handle = dlopen(std::filesystem::absolute(path).c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw PluginError("cannot load " + path + ": " + dlerror());
  any_loaded = true;
  std::shared_ptr<PluginLibrary> library(new PluginLibrary);
  library->handle_ = handle;
  library->path_ = path;
  void* symbol = dlsym(handle, api::kPluginEntry);
  if (!symbol)
    throw PluginError(path + " has no entry point " + api::kPluginEntry +
                      " (expected extern \"C\" const tubeswarm::api::ControllerPlugin* " + api::kPluginEntry + "())");
  const api::ControllerPlugin* entry = reinterpret_cast<api::PluginEntryFunction>(symbol)();
  if (!entry || !entry->create || !entry->destroy || !entry->name)
    throw PluginError(path + ": " + api::kPluginEntry + "() returned no name, create and destroy functions");
  if (entry->api_version != api::kControllerApiVersion)
    throw PluginError(path + " was built for controller API version " + std::to_string(entry->api_version) +
                      ", this tubeswarm has version " + std::to_string(api::kControllerApiVersion) +
                      ": rebuild it against this checkout's src/engine/controller_api.hpp");
  library->entry_ = entry;
  return library;
}

PluginLibrary::~PluginLibrary() {
  if (handle_) dlclose(handle_);
}

void fill_controller_config(const Scene& scene, PluginConfig& out) {
  const ControllerParams& c = scene.controller;
  api::ControllerConfig& k = out.config;
  k.k1 = c.k1;
  k.k2 = c.k2;
  k.k3 = c.k3;
  k.k4 = c.k4;
  k.h = c.h;
  k.v_max = c.v_max;
  k.eps_s = c.eps_s;
  k.safety_radius = scene.robots.safety_radius;
  k.avoidance_radius = scene.robots.avoidance_radius;
  k.tube_length = scene.tube.length();
  k.tube_closed = scene.tube.closed();
  k.dt = scene.simulation.dt;
  k.seed = scene.simulation.seed;
  k.robot_count = scene.robot_count();
  out.names.clear();
  out.values.clear();
  for (const auto& [name, value] : c.plugin_params) {
    out.names.push_back(name.c_str());
    out.values.push_back(value);
  }
  k.param_names = out.names.data();
  k.param_values = out.values.data();
  k.param_count = static_cast<int>(out.names.size());
}

std::unique_ptr<api::Controller> make_plugin_controller(const Scene& scene) {
  const std::shared_ptr<const PluginLibrary>& library = scene.controller.plugin;
  if (!library) throw PluginError("controller.type is plugin but no controller.plugin was loaded");
  PluginConfig config;
  fill_controller_config(scene, config);
  char error[512] = "";
  api::Controller* made = nullptr;
  try {
    made = library->entry().create(config.config, error, sizeof error);
  } catch (const std::exception& e) {  // a plugin's exception is its refusal, with its reason
    throw PluginError(std::string(library->entry().name) + " threw while creating its controller: " + e.what());
  } catch (...) {
    throw PluginError(std::string(library->entry().name) + " threw while creating its controller (something that is "
                      "not a std::exception)");
  }
  if (!made) {
    error[sizeof error - 1] = '\0';
    throw PluginError(std::string(library->entry().name) + " refused the scene: " + (error[0] ? error : "(it gave no reason)"));
  }
  return std::make_unique<PluginController>(library, made);
}

}  // namespace tubeswarm
