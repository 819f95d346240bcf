#include "render/camera.hpp"

#include <algorithm>
#include <cmath>

namespace tubeswarm {

namespace {
constexpr double kFollowEasing = 0.6;      // [s] time constant with which `follow` catches up with R_O
constexpr double kFollowMinimumSpan = 8.0;  // [robot safety radii] smallest width or height `follow` shows
constexpr int kRegionSamples = 64;          // cross-sections sampled along R_O for its bounding box
}  // namespace

namespace {

// pixel - rect's centre = A (world - centre): upright A = s [1 0; 0 -1] (image y runs down), turned
// A = s [0 1; 1 0], the upright map after a clockwise quarter turn (a rotation: no mirror image).
Eigen::Matrix2d world_to_pixel_matrix(const View& v) {
  const double s = v.pixels_per_metre;
  Eigen::Matrix2d a;
  if (v.turned) a << 0.0, s, s, 0.0;
  else a << s, 0.0, 0.0, -s;
  return a;
}

}  // namespace

Vec2 View::to_pixel(const Vec2& world) const {
  const Vec2 middle(rect.x + 0.5 * rect.width, rect.y + 0.5 * rect.height);
  return middle + world_to_pixel_matrix(*this) * (world - centre);
}

Vec2 View::to_world(const Vec2& pixel) const {
  const Vec2 middle(rect.x + 0.5 * rect.width, rect.y + 0.5 * rect.height);
  // A / s is a rotation or a reflection, so A^-1 = A^T / s^2.
  const double s2 = pixels_per_metre * pixels_per_metre;
  return centre + world_to_pixel_matrix(*this).transpose() * (pixel - middle) / s2;
}

// Clip = -1 + 2 pixel / frame size on both axes (the frame's top row is clip y = -1: see the header).
Mat3 View::world_to_clip(int frame_width, int frame_height) const {
  const Eigen::Matrix2d a = world_to_pixel_matrix(*this);
  const Vec2 offset = Vec2(rect.x + 0.5 * rect.width, rect.y + 0.5 * rect.height) - a * centre;
  const double sx = 2.0 / frame_width, sy = 2.0 / frame_height;
  auto f = [](double v) { return static_cast<float>(v); };
  return {f(sx * a(0, 0)), f(sy * a(1, 0)), 0, f(sx * a(0, 1)), f(sy * a(1, 1)), 0,
          f(-1.0 + sx * offset.x()), f(-1.0 + sy * offset.y()), 1};
}

Bounds View::visible() const {
  const double across = 0.5 * rect.width / pixels_per_metre, down = 0.5 * rect.height / pixels_per_metre;
  const Vec2 half = turned ? Vec2(down, across) : Vec2(across, down);
  return {centre - half, centre + half};
}

Mat3 pixel_to_clip(int frame_width, int frame_height) {
  return {2.0f / frame_width, 0, 0, 0, 2.0f / frame_height, 0, -1, -1, 1};
}

View fit_view(const Bounds& bounds, const PixelRect& rect, int margin, bool may_turn) {
  View v;
  v.rect = rect;
  v.centre = 0.5 * (bounds.lo + bounds.hi);
  const Vec2 span = (bounds.hi - bounds.lo).cwiseMax(Vec2::Constant(1e-6));
  const double w = std::max(1, rect.width - 2 * margin), h = std::max(1, rect.height - 2 * margin);
  const double upright = std::min(w / span.x(), h / span.y()), turned = std::min(w / span.y(), h / span.x());
  v.turned = may_turn && turned >= kTurnGain * upright;
  v.pixels_per_metre = v.turned ? turned : upright;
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
    if (!started_ || mode_ == CameraMode::Fit) current_ = fit_view(scene_bounds(scene), rect, margin, mode_ == CameraMode::Fit);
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
