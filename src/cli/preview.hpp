// tubeswarm preview, and validate --preview: the picture of a scene before it runs (render/preview.hpp).
#pragma once

#include <string>

#include "engine/scene.hpp"
#include "render/preview.hpp"

namespace tubeswarm::cli {

// Draws the preview of `scene` into the PNG file `out`, given by `flag`; refuses a path that is empty, a
// folder, a link or a device, or whose folder is missing (a located SceneError). Its exit status.
int preview_command(const Scene& scene, const std::string& flag, const std::string& out, const PreviewOptions& options,
                    bool quiet);

}  // namespace tubeswarm::cli
