// Shared by the renderer's tests: a small scene, one frame of it drawn as `tubeswarm render` draws it,
// and pixel lookups at world points.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/simulation.hpp"
#include "render/camera.hpp"
#include "render/colour_map.hpp"
#include "render/frame_renderer.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace tubeswarm::test {

// A straight tube 20 m long, 2 m half-width; a 3 x 3 block of robots at x = 2..4.4 and one alone at x = 15.
inline std::string small_render_yaml(const std::string& render, const std::string& size = "width: 320, height: 180") {
  return straight_tube_yaml(20, 2,
                            "    - grid: {origin: [2, -1.2], rows: 3, columns: 3, spacing: [1.2, 1.2]}\n"
                            "    - positions: [[15, 0.5]]\n",
                            "render: {" + size + ", " + render + "}\n");
}

struct Frame {
  Image image;
  View view;
  PixelRect panel;
  PixelRect hud_text;
  PixelRect view_area;
  std::vector<PlacedLabel> labels;  // the entrance and exit labels where the HUD placed them
  Rgba at(const Vec2& world) const {
    const Vec2 p = view.to_pixel(world);
    const auto px = image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
    return {px[0], px[1], px[2], px[3]};
  }
};

// Draws `state` of `scene` as one full-frame panel.
inline Frame draw_frame(const Scene& scene, const State& state, double density_scale = 0.0) {
  FrameRenderer renderer(scene, scene.render.width, scene.render.height);
  renderer.set_density_scale(density_scale > 0.0 ? density_scale : initial_density_scale(scene, state));
  Frame f;
  f.panel = {0, 0, scene.render.width, scene.render.height};
  Camera camera(scene.render.camera);
  renderer.begin_frame();
  renderer.draw_panel(state, to_string(scene.controller.type), camera, f.panel);
  f.image = renderer.end_frame();
  // The same view the panel used: a fit camera is a pure function of the tube and the panel.
  Camera again(scene.render.camera);
  f.view = again.view(scene, state, state.occupied, renderer.view_area(f.panel), renderer.view_margin(f.panel), 0.0);
  f.hud_text = renderer.hud_text_area(f.panel);
  f.view_area = renderer.view_area(f.panel);
  f.labels = renderer.placed_labels();
  return f;
}

// ffprobe's view of a video's first stream: codec_name, width, height, pix_fmt and nb_read_frames.
inline nlohmann::json probe_video(const std::filesystem::path& video) {
  const CommandResult r = run_shell("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                                    "stream=codec_name,width,height,pix_fmt,nb_read_frames -of json '" +
                                    video.string() + "'");
  return nlohmann::json::parse(r.output).at("streams").at(0);
}

// frame_NNNNN.png, as `tubeswarm render --frames` names frame k.
inline std::string frame_name(long k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05ld.png", k);
  return name;
}

// The robots' fill, kRobot of render/palette.hpp in 8-bit sRGB.
inline const Rgba kRobotColour = {54, 212, 143, 255};

inline int channel_distance(const Rgba& a, const Rgba& b) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a[c]) - int(b[c])));
  return d;
}

}  // namespace tubeswarm::test
