// The modules the executable loads from beside itself on first use: the renderer and the trajectory writer.
#include <filesystem>
#include <stdexcept>

#include <dlfcn.h>

#include "render/renderer_module.hpp"
#include "trajectories/trajectory_module.hpp"

namespace tubeswarm {

namespace {

// The module's entry point's result; throws std::runtime_error naming the file and the loader's reason.
// The entry is called through its own type, `const Module* (*)()`, as UBSan's function check wants.
template <class Module>
const Module* load(const std::string& folder, const char* library, const char* entry_name, const char* what) {
  const std::string path = (std::filesystem::path(folder) / library).string();
  // RTLD_LOCAL: the module's libraries (Mesa, LLVM, HDF5) stay out of the executable's symbol lookups.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr)
    throw std::runtime_error(std::string("cannot load the ") + what + " " + path + ": " + ::dlerror() +
                             " (it is built beside the executable: tools/build.sh)");
  using Entry = const Module* (*)();
  const auto entry = reinterpret_cast<Entry>(::dlsym(handle, entry_name));
  if (entry == nullptr)
    throw std::runtime_error(std::string("cannot load the ") + what + " " + path + ": it has no " + entry_name +
                             " (not tubeswarm's?)");
  return entry();
}

}  // namespace

const RendererModule& load_renderer(const std::string& folder) {
  static const RendererModule* module = load<RendererModule>(folder, kRendererLibrary, kRendererEntry, "renderer");
  return *module;
}

const TrajectoryModule& load_trajectories(const std::string& folder) {
  static const TrajectoryModule* module =
      load<TrajectoryModule>(folder, kTrajectoryLibrary, kTrajectoryEntry, "trajectory writer");
  return *module;
}

}  // namespace tubeswarm
