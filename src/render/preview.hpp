// tubeswarm preview: one picture of what a scene will run, before it runs. The tube as a frame draws it
// (walls, curve, narrow sections, entrance and exit, the robots at t = 0, with their ids if asked), and
// under it a plot of r_u(l) and r_d(l) against l with r_s and 2 r_s marked, beside the regularity margin of
// Assumption 1 and the safety preflight's findings.
#pragma once

#include <string>

#include "engine/scene.hpp"
#include "render/camera.hpp"

namespace tubeswarm {

struct PreviewOptions {
  std::string path;      // the PNG to write
  int width = 1600, height = 1000;  // [px]
  bool labels = false;   // each robot's id at its centre
};

struct PreviewReport {
  View tube_view;        // where the tube panel maps the world (tests find robots and walls with it)
  PixelRect plot;        // the width plot's axes area [px]
  double seconds = 0.0;  // [s] drawing and writing
};

// Draws the preview and writes it atomically; throws std::runtime_error (OpenGL, the font, the file).
PreviewReport preview(const Scene& scene, const PreviewOptions& options);

// The largest kappa r on the inner side of a bend over the tube, max over l of max(kappa r_u, -kappa r_d),
// and where: Assumption 1 holds locally while it is below 1.
struct RegularityMargin {
  double worst = 0.0;  // kappa r, dimensionless
  double at = 0.0;     // [m] its l
};
RegularityMargin regularity_margin(const Tube& tube);

}  // namespace tubeswarm
