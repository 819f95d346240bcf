// Draws frames of a run (the paper's figures are the model): the tube filled, its walls, the generating
// curve dashed, narrow cross-sections shaded, entrance and exit marked; a density layer under the
// robots; each robot a disc of radius r_s with an outline and a velocity arrow, red while Box2D sees it
// touching; and a HUD of time, counts, controller, colour bar and scale bar. One frame may hold several
// panels (tubeswarm compare draws two). Its parts: the GPU resources (frame_gpu.hpp), the tube layer
// (tube_layer.cpp), the robot layer (robot_layer.cpp) and the HUD (hud.cpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/stopwatch.hpp"
#include "engine/scene.hpp"
#include "engine/state.hpp"
#include "render/camera.hpp"
#include "render/colour_map.hpp"
#include "render/font.hpp"
#include "render/gl_context.hpp"
#include "render/image.hpp"
#include "render/label_placement.hpp"
#include "render/shader_program.hpp"

namespace tubeswarm {

namespace frame {
struct Text;      // palette.hpp
struct FrameGpu;  // frame_gpu.hpp
}  // namespace frame

// Drawing in frame pixels over the panels (the preview's plot): lines and text in any colour.
struct OverlayColour {
  float r, g, b, a = 1.0f;
};
struct Overlay {
  struct Line {
    std::vector<Vec2> pixels;  // [px] a polyline, y down from the frame's top
    float width = 1.0f;        // [px]
    OverlayColour colour{0, 0, 0, 1};
  };
  struct Text {
    std::string text;
    float x = 0, y = 0;        // [px] the baseline's start, or its middle if centred
    OverlayColour colour{0, 0, 0, 1};
    bool centred = false;
  };
  std::vector<Line> lines;
  std::vector<Text> texts;
};

// A label the HUD placed: its text and its ink's box in frame pixels.
struct PlacedLabel {
  std::string text;
  PixelBox box;
};

struct FrameTimes {
  long frames = 0;
  double render = 0.0;    // [s] drawing, up to the resolved frame
  double readback = 0.0;  // [s] glReadPixels
};

class FrameRenderer {
 public:
  // The density layer is density.cpp's KDE, rho_hat(p) = 1/(2 pi N h^2) sum_j exp(-|p - p_j|^2 / (2 h^2))
  // over the robots in the tube (model.md section 4), with the scene's h and N, at the texels' centres by
  // linear binning and a separable convolution in single precision (density_grid.hpp), each kernel cut at
  // kKernelReach h: exp(-12.5) = 4e-6 of its peak.
  static constexpr double kKernelReach = 5.0;  // [h]
  struct FieldSample {
    Vec2 at;     // [m] a texel's centre
    double rho;  // [1/m^2] the field there
  };

  // A renderer of width x height frames with scene.render's layers; throws std::runtime_error if OpenGL
  // or the font cannot be set up.
  FrameRenderer(const Scene& scene, int width, int height, const std::string& font_file = kDefaultFontFile);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  void begin_frame();
  // Draws `state` of the scene into `rect` of the frame; `label` names the controller in the HUD.
  void draw_panel(const State& state, const std::string& label, Camera& camera, const PixelRect& rect);
  // Draws lines and text in frame pixels over what is drawn so far.
  void draw_overlay(const Overlay& overlay);
  // The view of the last panel drawn.
  const View& last_view() const { return last_view_; }
  int font_size() const { return font_.pixel_size(); }
  float text_width(const std::string& text) const { return font_.measure(text); }
  // Resolves the multisampling, if any, and reads the frame back, top row first.
  const Image& end_frame();

  const Image& image() const { return image_; }
  const FrameTimes& times() const { return times_; }
  std::string gl_renderer() const { return context_.renderer(); }
  int samples() const;  // MSAA samples per pixel in use: scene.render.samples, or OpenGL's most if fewer
  double density_scale() const { return density_scale_; }   // [1/m^2] top of the density colour bar
  void set_density_scale(double scale) { density_scale_ = scale; }
  // The density field of the last panel drawn with a density layer, read back texel by texel (tests
  // compare it with density.cpp's kernel_density).
  std::vector<FieldSample> density_field() const;
  // Where the HUD's text of a panel is drawn (tests look for it there).
  PixelRect hud_text_area(const PixelRect& panel) const;
  // The pixel rectangle of a panel in which the tube is framed.
  PixelRect view_area(const PixelRect& panel) const;
  int view_margin(const PixelRect& panel) const;
  // The entrance and exit labels of the last panel drawn, where they were placed (none left out).
  const std::vector<PlacedLabel>& placed_labels() const { return placed_labels_; }

 private:
  // The tube layer (tube_layer.cpp).
  void splat_density(const State& state, const View& view, const PixelRect& rect);
  void draw_interior(const OccupiedRegion& region, bool empty, const View& view);
  void draw_tube_lines(const State& state, const View& view);
  // The robot layer (robot_layer.cpp).
  void draw_robots(const State& state, const View& view);
  // The HUD (hud.cpp).
  void draw_hud(const State& state, const std::string& label, const View& view, const PixelRect& rect);
  void hud_top_line(const State& state, const std::string& label, const PixelRect& rect, std::vector<frame::Text>& out) const;
  void hud_robot_ids(const State& state, const View& view, const PixelRect& rect, std::vector<frame::Text>& out) const;
  void hud_bands(const View& view, const PixelRect& rect, std::vector<frame::Text>& out);
  void hud_end_labels(const View& view, const PixelRect& rect, const std::vector<PixelBox>& bars,
                      std::vector<frame::Text>& out);
  PixelBox ink_box(const std::string& text, float x, float y) const;  // of the glyphs laid out from baseline (x, y)
  void draw_colour_bar_gradient(float x0, float x1, float y, float height);
  float hud_pad() const;
  void draw_texts(const std::vector<frame::Text>& texts);

  const Scene& scene_;
  int width_, height_;
  OffscreenContext context_;  // first: every member below needs its GL context
  Font font_;
  std::unique_ptr<frame::FrameGpu> gpu_;
  Image image_;
  std::vector<NarrowSection> narrow_;  // shaded light blue
  std::vector<Rgba> estimate_fill_;    // render.estimates: the density colour map, robots filled by rho_hat_i
  FrameTimes times_;
  double density_scale_ = 1.0;
  View last_view_;
  std::vector<PlacedLabel> placed_labels_;
  Clock::time_point frame_start_;
};

// 1.25 x the largest rho_hat at a robot of `state`: a colour-bar top that the swarm's starting block,
// usually its densest moment, does not saturate; for a tube that starts empty (arrivals), 1.25 x the
// largest desired density of the whole tube filled.
double initial_density_scale(const Scene& scene, const State& state);

}  // namespace tubeswarm
