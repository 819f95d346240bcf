// The frame's robot layer: bodies, headings, filter rings and velocity arrows, over the tube layer.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/physics.hpp"
#include "engine/robot_model.hpp"
#include "render/frame_gpu.hpp"
#include "render/frame_renderer.hpp"

namespace tubeswarm {

using namespace frame;

// The robots: their bodies, discs of body_radius (r_s by default) at their centres, red while touching,
// orange in breach of the envelope, ringed where the safety filter acted; a unicycle's heading as a tick
// from its centre to its rim; arrows from the rim along v_i, from the controlled point (the centre but for
// unicycles), clipped to the tube's interior.
void FrameRenderer::draw_robots(const State& state, const View& view) {
  FrameGpu& g = *gpu_;
  const RenderParams& r = scene_.render;
  const double px = 1.0 / view.pixels_per_metre;  // [m] one pixel
  const Mat3 world = view.world_to_clip(width_, height_);
  const double rs = scene_.robots.safety_radius, body = scene_.robots.body_radius;
  const double rs_px = body * view.pixels_per_metre;
  const bool headings = model_spec(scene_.robots.model).turns;
  g.instances.resize(state.active.size() * kInstanceStride);
  Batch& over = g.over;
  over.clear(px);
  Batch& arrows = g.arrows;
  arrows.clear(px);
  const Colour arrow = r.layer == DensityLayer::Density ? kArrowOnField : kArrowOnPlain;
  for (size_t k = 0; k < state.active.size(); ++k) {
    const int i = state.active[k];
    const Vec2 p = state.pos.col(i), c = state.centre.col(i);
    const float xy[2] = {static_cast<float>(c.x()), static_cast<float>(c.y())};
    std::memcpy(&g.instances[k * kInstanceStride], xy, sizeof xy);
    if (headings) {
      const Vec2 ahead(std::cos(state.heading[i]), std::sin(state.heading[i]));
      over.segment(c, c + ahead * body, kArrowWidth * px, kRobotOutline);
    }
    const bool touching = state.physics && state.physics->touching(i);
    const bool breaching = static_cast<size_t>(i) < state.breaching.size() && state.breaching[i];
    Rgba fill = to_rgba8(touching ? kTouching : breaching ? kBreaching : kRobot);
    if (!touching && !breaching && !estimate_fill_.empty() && static_cast<size_t>(i) < state.estimate.size() &&
        std::isfinite(state.estimate[i].rho_hat)) {  // its own rho_hat_i on the density bar's scale
      const double at = std::clamp(state.estimate[i].rho_hat / density_scale_, 0.0, 1.0);
      fill = estimate_fill_[static_cast<size_t>(std::lround(at * (estimate_fill_.size() - 1)))];
    }
    std::memcpy(&g.instances[k * kInstanceStride + 2 * sizeof(float)], fill.data(), 4);
    if (static_cast<size_t>(i) < state.filtered.size() && state.filtered[i])  // a ring just outside the body
      over.ring(c, body + 2.0 * kArrowWidth * px, kArrowWidth * px, kFilterRing, kRingSegments);
    if (!r.velocity_arrows) continue;
    // Length proportional to speed: 2 r_s at v_max.
    const Vec2 v = state.vel.col(i);
    const double speed = v.norm();
    const double length = 2.0 * rs * speed / scene_.controller.v_max;
    if (length * view.pixels_per_metre < 3.0) continue;
    const Vec2 u = v / speed, side(-u.y(), u.x());
    const Vec2 start = p + u * rs, tip = start + u * length;
    const double head = std::min(0.45 * length, std::max(4.0 * px, 0.35 * rs));
    arrows.segment(start, tip - u * head, kArrowWidth * px, arrow);
    arrows.soft_triangle(tip, tip - u * head + side * (0.5 * head), tip - u * head - side * (0.5 * head), arrow);
  }
  glBindBuffer(GL_ARRAY_BUFFER, g.instance_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.instances.size()), g.instances.data(), GL_STREAM_DRAW);
  if (!state.active.empty()) {
    g.disc.use();
    g.disc.set_mat3("to_clip", world.data());
    g.disc.set("radius", static_cast<float>(body));
    g.disc.set("pixels_per_metre", static_cast<float>(view.pixels_per_metre));
    g.disc.set("outline_width", rs_px < 2.0 ? 0.0f : static_cast<float>(std::clamp(0.15 * rs_px, 0.75, 2.0)));
    g.disc.set("outline", kRobotOutline.r, kRobotOutline.g, kRobotOutline.b, 1.0f);
    glBindVertexArray(g.disc_vao);
    glDrawArraysInstanced(GL_TRIANGLES, 0, 6, static_cast<GLsizei>(state.active.size()));
  }
  g.draw_batch(over, world);
  // Arrows only over the interior (stencil 1, drawn by the tube layer): past a wall a white arrow would
  // vanish into the page, and a dark one would seem to leave the tube.
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_EQUAL, 1, 0xFF);
  glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  g.draw_batch(arrows, world);
  glDisable(GL_STENCIL_TEST);
}

}  // namespace tubeswarm
