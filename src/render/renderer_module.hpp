// The renderer as a module of its own: libtubeswarm_render.so holds everything that draws (OSMesa and the
// LLVM it pulls in, FreeType, libpng), and the executable loads it only when frames are to be drawn. run,
// validate, bench and --help then start without relocating LLVM (docs/performance.md, start-up).
#pragma once

#include <string>
#include <vector>

#include "render/preview.hpp"
#include "render/recording.hpp"

namespace tubeswarm {

// What the executable calls in the module: the recording's entry points (recording.hpp).
struct RendererModule {
  RecordingReport (*record)(std::vector<Take>& takes, const RecordingOptions& options,
                            const std::vector<RunObserver*>& observers);
  std::string (*render_json)(const RecordingReport& report);
  PreviewReport (*preview)(const Scene& scene, const PreviewOptions& options);
};

inline constexpr const char* kRendererLibrary = "libtubeswarm_render.so";  // beside the executable
inline constexpr const char* kRendererEntry = "tubeswarm_renderer_module";  // the module's one C symbol

// The module in `folder`, loaded on the first call; throws std::runtime_error naming the file and the
// dynamic loader's reason if it cannot be loaded. Defined by the executable (src/cli/load_module.cpp).
const RendererModule& load_renderer(const std::string& folder);

}  // namespace tubeswarm

// Defined by the module (src/render/renderer_module.cpp): its entry points.
extern "C" const tubeswarm::RendererModule* tubeswarm_renderer_module();
