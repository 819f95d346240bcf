#include "render/renderer_module.hpp"

extern "C" const tubeswarm::RendererModule* tubeswarm_renderer_module() {
  static const tubeswarm::RendererModule module{&tubeswarm::record, &tubeswarm::render_json, &tubeswarm::preview};
  return &module;
}
