#include <filesystem>
#include <stdexcept>

#include <dlfcn.h>

#include "render/renderer_module.hpp"

namespace tubeswarm {

const RendererModule& load_renderer(const std::string& folder) {
  static const RendererModule* module = nullptr;
  if (module) return *module;
  const std::string path = (std::filesystem::path(folder) / kRendererLibrary).string();
  // RTLD_LOCAL: the module's libraries (Mesa, LLVM) stay out of the executable's symbol lookups.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr)
    throw std::runtime_error("cannot load the renderer " + path + ": " + ::dlerror() +
                             " (it is built beside the executable: tools/build.sh)");
  using Entry = const RendererModule* (*)();
  const auto entry = reinterpret_cast<Entry>(::dlsym(handle, kRendererEntry));
  if (entry == nullptr)
    throw std::runtime_error("cannot load the renderer " + path + ": it has no " + kRendererEntry + " (not tubeswarm's?)");
  module = entry();
  return *module;
}

}  // namespace tubeswarm
