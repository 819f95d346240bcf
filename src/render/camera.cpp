#include "render/camera.hpp"

#include <algorithm>
#include <cmath>

namespace tubeswarm {

namespace {
constexpr double kFollowEasing = 0.6;      // [s] time constant with which `follow` catches up with R_O
constexpr double kFollowMinimumSpan = 8.0;  // [robot safety radii] smallest width or height `follow` shows
constexpr int kRegionSamples = 64;          // cross-sections sampled along R_O for its bounding box
}  // namespace

Vec2 View::to_pixel(const Vec2& world) const {
  return {rect.x + 0.5 * rect.width + (world.x() - centre.x()) * pixels_per_metre,
          rect.y + 0.5 * rect.height - (world.y() - centre.y()) * pixels_per_metre};
}

Mat3 View::world_to_clip(int frame_width, int frame_height) const {
  const double s = pixels_per_metre;
  const double a = 2.0 * s / frame_width, b = -2.0 * s / frame_height;
  const double c = -1.0 + 2.0 * (rect.x + 0.5 * rect.width - centre.x() * s) / frame_width;
  const double d = -1.0 + 2.0 * (rect.y + 0.5 * rect.height + centre.y() * s) / frame_height;
  return {static_cast<float>(a), 0, 0, 0, static_cast<float>(b), 0, static_cast<float>(c), static_cast<float>(d), 1};
}

Bounds View::visible() const {
  const Vec2 half(0.5 * rect.width / pixels_per_metre, 0.5 * rect.height / pixels_per_metre);
  return {centre - half, centre + half};
}

Mat3 pixel_to_clip(int frame_width, int frame_height) {
  return {2.0f / frame_width, 0, 0, 0, 2.0f / frame_height, 0, -1, -1, 1};
}

View fit_view(const Bounds& bounds, const PixelRect& rect, int margin) {
  View v;
  v.rect = rect;
  v.centre = 0.5 * (bounds.lo + bounds.hi);
  const Vec2 span = (bounds.hi - bounds.lo).cwiseMax(Vec2::Constant(1e-6));
  const double w = std::max(1, rect.width - 2 * margin), h = std::max(1, rect.height - 2 * margin);
  v.pixels_per_metre = std::min(w / span.x(), h / span.y());
  return v;
}

Bounds tube_bounds(const Walls& walls) {
  Bounds b;
  for (const Vec2& p : walls.upper()) b.add(p);
  for (const Vec2& p : walls.lower()) b.add(p);
  return b;
}

Bounds scene_bounds(const Scene& scene) {
  Bounds b = tube_bounds(scene.walls);
  if (scene.arena.present) {
    b.add(scene.arena.lo);
    b.add(scene.arena.hi);
  }
  return b;
}

View Camera::view(const Scene& scene, const State& state, const OccupiedRegion& region, const PixelRect& rect,
                  int margin, double frame_seconds) {
  if (mode_ == CameraMode::Fit || state.active.empty()) {
    if (!started_ || mode_ == CameraMode::Fit) current_ = fit_view(scene_bounds(scene), rect, margin);
    started_ = true;
    return current_;
  }
  // R_O's cross-sections and the robots themselves.
  Bounds b;
  for (int k = 0; k <= kRegionSamples; ++k) {
    const double l = region.l_b + (region.l_f - region.l_b) * k / kRegionSamples;
    const Tube::SectionEnds ends = scene.tube.section_ends(l);
    b.add(ends.upper);
    b.add(ends.lower);
  }
  for (int i : state.active) b.add(state.pos.col(i));
  const Vec2 middle = 0.5 * (b.lo + b.hi);
  const Vec2 half = (0.5 * (b.hi - b.lo)).cwiseMax(Vec2::Constant(0.5 * kFollowMinimumSpan * scene.robots.safety_radius));
  const View target = fit_view({middle - half, middle + half}, rect, margin);
  if (!started_) {
    current_ = target;
    started_ = true;
    return current_;
  }
  // First-order easing: the same scene and frame rate give the same camera path.
  const double f = 1.0 - std::exp(-frame_seconds / kFollowEasing);
  current_.rect = rect;
  current_.centre += f * (target.centre - current_.centre);
  current_.pixels_per_metre *= std::pow(target.pixels_per_metre / current_.pixels_per_metre, f);
  return current_;
}

}  // namespace tubeswarm
