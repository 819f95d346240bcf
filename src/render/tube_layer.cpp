// The frame's tube layer (model.md sections 2 and 4): the tube's interior filled plain or by the density
// layer (rho_hat by the GPU's KDE, or its error against rho_d over R_O), and the lines under the robots.
#include <algorithm>
#include <cmath>

#include "render/frame_gpu.hpp"
#include "render/frame_renderer.hpp"

namespace tubeswarm {

using namespace frame;

// The density layer's field: rho_hat at the texels' centres, computed on the CPU by linear binning and a
// separable convolution (density_grid.hpp), uploaded into the float texture the interior samples: at 10,000
// robots far faster on llvmpipe than adding each robot's kernel as a quad by the blend stage (docs/rendering.md).
void FrameRenderer::splat_density(const State& state, const View& view, const PixelRect& rect) {
  FrameGpu& g = *gpu_;
  const double h = scene_.controller.h;
  const Bounds seen = view.visible();
  const double texel = std::max(kFieldTexel * h, 1.0 / view.pixels_per_metre);
  // No more texels along a world axis than pixels it spans: a turned view spans world x down the frame.
  const int x_pixels = view.turned ? rect.height : rect.width, y_pixels = view.turned ? rect.width : rect.height;
  const int nx = std::clamp(static_cast<int>(std::ceil((seen.hi.x() - seen.lo.x()) / texel)), kFieldMinTexels,
                            std::min(x_pixels, g.field_width));
  const int ny = std::clamp(static_cast<int>(std::ceil((seen.hi.y() - seen.lo.y()) / texel)), kFieldMinTexels,
                            std::min(y_pixels, g.field_height));
  // World -> the field's texture coordinates over its nx x ny corner.
  const double sx = 1.0 / (seen.hi.x() - seen.lo.x()), sy = 1.0 / (seen.hi.y() - seen.lo.y());
  const double fx = static_cast<double>(nx) / g.field_width, fy = static_cast<double>(ny) / g.field_height;
  const Mat3 to_field = {static_cast<float>(sx * fx), 0, 0, 0, static_cast<float>(sy * fy), 0,
                         static_cast<float>(-sx * seen.lo.x() * fx), static_cast<float>(-sy * seen.lo.y() * fy), 1};
  g.field.use();
  g.field.set_mat3("to_field", to_field.data());

  g.field_nx = nx;
  g.field_ny = ny;
  g.field_seen = seen;
  g.density.compute(state.pos, state.active, h, kKernelReach * h, seen, nx, ny);
  // Zero over the corner, then the texels that hold mass.
  glBindFramebuffer(GL_FRAMEBUFFER, g.field_fbo);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, nx, ny);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  if (g.density.width > 0) {
    glBindTexture(GL_TEXTURE_2D, g.field_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage2D(GL_TEXTURE_2D, 0, g.density.x0, g.density.y0, g.density.width, g.density.height, GL_RED, GL_FLOAT,
                    g.density.field.data());
  }
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
}

std::vector<FrameRenderer::FieldSample> FrameRenderer::density_field() const {
  const FrameGpu& g = *gpu_;
  std::vector<float> texels(static_cast<size_t>(g.field_nx) * g.field_ny);
  if (texels.empty()) return {};
  glBindFramebuffer(GL_FRAMEBUFFER, g.field_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, g.field_nx, g.field_ny, GL_RED, GL_FLOAT, texels.data());
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  check_gl("reading the density field back");
  const Vec2 size = g.field_seen.hi - g.field_seen.lo;
  std::vector<FieldSample> out;
  out.reserve(texels.size());
  for (int y = 0; y < g.field_ny; ++y)
    for (int x = 0; x < g.field_nx; ++x)
      out.push_back({g.field_seen.lo + Vec2((x + 0.5) / g.field_nx * size.x(), (y + 0.5) / g.field_ny * size.y()),
                     texels[static_cast<size_t>(y) * g.field_nx + x]});
  return out;
}

void FrameRenderer::draw_interior(const OccupiedRegion& region, bool empty, const View& view) {
  FrameGpu& g = *gpu_;
  const RenderParams& r = scene_.render;
  g.field.use();
  g.field.set_mat3("to_clip", view.world_to_clip(width_, height_).data());
  const int layer = r.layer == DensityLayer::Density ? 0 : r.layer == DensityLayer::Error ? 1 : 3;
  g.field.set("layer", layer);
  g.field.set("plain", kTubeFill.r, kTubeFill.g, kTubeFill.b, 1.0f);
  g.field.set("scale", static_cast<float>(r.layer == DensityLayer::Error ? r.error_scale : density_scale_));
  g.field.set("region_start", static_cast<float>(region.l_b));
  g.field.set("region_length", empty ? -1.0f : static_cast<float>(region.l_f - region.l_b));
  g.field.set("tube_length", static_cast<float>(scene_.tube.length()));
  g.field.set("closed", scene_.tube.closed() ? 1 : 0);
  g.field.set("A", static_cast<float>(region.A));
  g.field.set("field", 0);
  g.field.set("colour_map", 1);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, g.field_texture);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_1D, g.maps[r.layer == DensityLayer::Error ? 1 : 0]);
  glActiveTexture(GL_TEXTURE0);
  glDisable(GL_BLEND);
  // Stencil 1 where the interior is drawn: the robot layer clips the velocity arrows to it.
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_ALWAYS, 1, 0xFF);
  glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
  g.fit_interior(1.0 / view.pixels_per_metre);
  glBindVertexArray(g.interior_vao);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, g.interior_vertices);
  glDisable(GL_STENCIL_TEST);
}

// Under the robots: narrow sections, the generating curve, the walls (and the arena's), the controller's
// links, entrance and exit.
void FrameRenderer::draw_tube_lines(const State& state, const View& view) {
  FrameGpu& g = *gpu_;
  const RenderParams& r = scene_.render;
  const Tube& tube = scene_.tube;
  const double px = 1.0 / view.pixels_per_metre;  // [m] one pixel
  const Mat3 world = view.world_to_clip(width_, height_);
  Batch& under = g.under;
  under.clear(px);
  for (const NarrowSection& n : narrow_) {
    const int steps = std::max(2, static_cast<int>(std::ceil((n.to - n.from) / (4 * px))));
    for (int k = 0; k < steps; ++k) {
      const double a = n.from + (n.to - n.from) * k / steps, b = n.from + (n.to - n.from) * (k + 1) / steps;
      const Tube::SectionEnds at_a = tube.section_ends(a), at_b = tube.section_ends(b);
      under.quad(at_a.lower, at_b.lower, at_b.upper, at_a.upper, kNarrowShade);
    }
    for (double l : {n.from, n.to}) {
      const Tube::SectionEnds ends = tube.section_ends(l);
      under.segment(ends.lower, ends.upper, kCurveWidth * px, kNarrowEdge);
    }
  }
  const Colour curve = r.layer == DensityLayer::Density ? kCurveOnField : kCurveOnPlain;
  const double dash = kDash * px, gap = kGap * px;
  std::vector<Vec2> points;
  for (double l = 0.0; l < tube.length(); l += dash + gap) {
    points.clear();
    const double end = std::min(l + dash, tube.length());
    for (int k = 0; k <= 4; ++k) points.push_back(tube.frame(l + (end - l) * k / 4).point);
    under.polyline(points, kCurveWidth * px, curve);
  }
  if (scene_.arena.present) {  // the testbed's floor, whose edges are Box2D walls too
    const Vec2 lo = scene_.arena.lo, hi = scene_.arena.hi;
    under.polyline({lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}, lo}, kWallWidth * px, kWall);
  }
  under.polyline(scene_.walls.upper(), kWallWidth * px, kWall);
  under.polyline(scene_.walls.lower(), kWallWidth * px, kWall);
  if (r.graph) {  // the links the controller used in its last step, between the controlled points
    const Colour link = r.layer == DensityLayer::Density ? kGraphOnField : kGraphOnPlain;
    for (auto [a, b] : state.links) under.segment(state.pos.col(a), state.pos.col(b), kArrowWidth * px, link);
  }
  if (scene_.walls.closed()) {
    under.segment(scene_.walls.upper().back(), scene_.walls.upper().front(), kWallWidth * px, kWall);
    under.segment(scene_.walls.lower().back(), scene_.walls.lower().front(), kWallWidth * px, kWall);
  } else {
    const Tube::SectionEnds entrance = tube.section_ends(0.0), way_out = tube.section_ends(tube.length());
    under.segment(entrance.lower, entrance.upper, kMarkWidth * px, kEntrance);
    under.segment(way_out.lower, way_out.upper, kMarkWidth * px, kExit);
  }
  g.draw_batch(under, world);

}

}  // namespace tubeswarm
