#include "render/frame_renderer.hpp"

#include <algorithm>
#include <cmath>

#include "engine/density.hpp"
#include "engine/simulation.hpp"
#include "render/frame_gpu.hpp"

namespace tubeswarm {

using namespace frame;

FrameRenderer::FrameRenderer(const Scene& scene, int width, int height, const std::string& font_file)
    : scene_(scene),
      width_(width),
      height_(height),
      font_(font_file, std::clamp(static_cast<int>(std::lround(height / 34.0)), 10, 64)),
      gpu_(std::make_unique<FrameGpu>(scene, width, height, font_, context_.max_samples())),
      image_(width, height),
      narrow_(scene.tube.narrow_sections(scene.robots.safety_radius)) {
  if (scene.render.estimates) estimate_fill_ = colour_table(ColourMap::Density);
}

FrameRenderer::~FrameRenderer() = default;

int FrameRenderer::samples() const { return gpu_->samples; }

int FrameRenderer::view_margin(const PixelRect& panel) const {
  return std::max(6, static_cast<int>(std::lround(0.025 * std::min(panel.width, panel.height))));
}

PixelRect FrameRenderer::hud_text_area(const PixelRect& panel) const {
  const int top = scene_.render.hud ? static_cast<int>(std::lround(1.7 * font_.line_height())) : 0;
  return {panel.x, panel.y, panel.width, top};
}

PixelRect FrameRenderer::view_area(const PixelRect& panel) const {
  if (!scene_.render.hud) return panel;
  const int top = hud_text_area(panel).height;
  const int bottom = static_cast<int>(std::lround(2.8 * font_.line_height()));
  return {panel.x, panel.y + top, panel.width, std::max(1, panel.height - top - bottom)};
}

void FrameRenderer::begin_frame() {
  frame_start_ = Clock::now();
  glBindFramebuffer(GL_FRAMEBUFFER, gpu_->msaa_fbo);
  glViewport(0, 0, width_, height_);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(kBackground.r, kBackground.g, kBackground.b, 1.0f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
}

// A panel: the tube layer (the density field, the interior, the lines under the robots), the robot layer,
// the HUD, and a hairline from the panel beside it.
void FrameRenderer::draw_panel(const State& state, const std::string& label, Camera& camera, const PixelRect& rect) {
  FrameGpu& g = *gpu_;
  const RenderParams& r = scene_.render;
  // R_O of the positions drawn (state.occupied describes those at the start of the last step).
  const OccupiedRegion& region = occupied_now(scene_, state);
  const View view = camera.view(scene_, state, region, view_area(rect), view_margin(rect), 1.0 / r.fps);
  last_view_ = view;
  placed_labels_.clear();

  if (r.layer != DensityLayer::None) splat_density(state, view, rect);
  glEnable(GL_SCISSOR_TEST);
  glScissor(rect.x, rect.y, rect.width, rect.height);  // frame rows run top first in GL's buffer too
  draw_interior(region, state.active.empty(), view);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  draw_tube_lines(state, view);
  draw_robots(state, view);
  if (r.hud) draw_hud(state, label, view, rect);
  if (rect.x > 0 || rect.y > 0) {  // a hairline between the panels of one frame
    Batch& line = g.hud;
    line.clear();
    if (rect.y > 0) line.rect(rect.x, rect.y, rect.x + rect.width, rect.y + 1, kSeparator);
    if (rect.x > 0) line.rect(rect.x, rect.y, rect.x + 1, rect.y + rect.height, kSeparator);
    g.draw_batch(line, pixel_to_clip(width_, height_));
  }
  glDisable(GL_SCISSOR_TEST);
  check_gl("drawing a panel");
}

const Image& FrameRenderer::end_frame() {
  FrameGpu& g = *gpu_;
  // One sample a pixel needs no resolve: the frame is read from where it was drawn.
  const GLuint frame = g.samples > 1 ? g.resolve_fbo : g.msaa_fbo;
  if (g.samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g.msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.resolve_fbo);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glFinish();
  const Clock::time_point drawn = Clock::now();
  glBindFramebuffer(GL_READ_FRAMEBUFFER, frame);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image_.rgba.data());
  const Clock::time_point read = Clock::now();
  check_gl("reading the frame back");
  times_.frames += 1;
  times_.render += std::chrono::duration<double>(drawn - frame_start_).count();
  times_.readback += std::chrono::duration<double>(read - drawn).count();
  return image_;
}

double initial_density_scale(const Scene& scene, const State& state) {
  if (state.active.empty()) {
    // A tube that starts empty (robots.inflow): the desired density of the whole tube filled, rho_d =
    // r_c / A with A over [0, L] (model.md section 3), at its widest, with the same headroom.
    const Tube& tube = scene.tube;
    const double A = tube.flow_integral(0.0, tube.length());
    double widest = 0.0;
    for (double l : tube.samples(tube.length() / 1000.0)) widest = std::max(widest, tube.r_c(l).value);
    return A > 0.0 ? 1.25 * widest / A : 1.0;
  }
  const double h = scene.controller.h;
  NeighborGrid grid;
  KernelNeighbours neighbours{&grid, 8.0 * h};
  grid.build(state.pos, state.active, 0.5 * neighbours.radius);
  std::vector<double> rho(static_cast<size_t>(state.pos.cols()), 0.0), scratch;
  Eigen::Matrix2Xd grad = Eigen::Matrix2Xd::Zero(2, state.pos.cols());
  kernel_density_at_robots(state.pos, state.active, h, neighbours, 1, rho, grad, scratch);
  double peak = 0.0;
  for (int i : state.active) peak = std::max(peak, rho[static_cast<size_t>(i)]);
  return 1.25 * peak;
}

}  // namespace tubeswarm
