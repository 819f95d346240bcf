// Where a panel of the frame looks: a world rectangle mapped onto a pixel rectangle, uniformly scaled.
// `fit` frames the whole tube, turned a quarter when that shows it larger; `follow` frames the occupied
// region R_O, upright, and eases towards it.
#pragma once

#include <array>

#include "base/geometry.hpp"
#include "engine/scene.hpp"
#include "engine/state.hpp"

namespace tubeswarm {

struct PixelRect {
  int x = 0, y = 0;           // [px] top-left corner, y down from the frame's top
  int width = 0, height = 0;  // [px]
};

struct Bounds {
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);  // [m]
  void add(const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool empty() const { return !(lo.x() <= hi.x()); }
};

using Mat3 = std::array<float, 9>;  // column-major, as glUniformMatrix3fv reads it

struct View {
  Vec2 centre = Vec2::Zero();     // [m] world point at the rectangle's centre
  double pixels_per_metre = 1.0;
  PixelRect rect;
  bool turned = false;  // a quarter turn clockwise: world +y points right, world +x points down


  Vec2 to_pixel(const Vec2& world) const;
  Vec2 to_world(const Vec2& pixel) const;  // to_pixel's inverse
  // World -> clip space of a frame of frame_width x frame_height pixels; the frame's top row lands in
  // the bottom row of OpenGL's buffer, which glReadPixels returns first, so frames read top row first.
  Mat3 world_to_clip(int frame_width, int frame_height) const;
  // The world rectangle the view shows.
  Bounds visible() const;
};

// Frame pixels -> clip space, top row first as in View::world_to_clip.
Mat3 pixel_to_clip(int frame_width, int frame_height);

// A fit shows its bounds turned only when that makes them this much larger: below it, a reader's
// re-orientation costs more than the pixels gain.
inline constexpr double kTurnGain = 1.2;

// The view showing `bounds` whole inside `rect`, centred, with `margin` pixels to spare on every side;
// turned a quarter if `may_turn` and that shows them kTurnGain times larger (a tall scene in a wide frame).
View fit_view(const Bounds& bounds, const PixelRect& rect, int margin, bool may_turn = false);

// Both walls of the tube, whole.
Bounds tube_bounds(const Walls& walls);
// What a whole-scene view shows: the tube, and the arena round it if the scene has one.
Bounds scene_bounds(const Scene& scene);

class Camera {
 public:
  explicit Camera(CameraMode mode = CameraMode::Fit) : mode_(mode) {}
  // The view for this frame of `state`, whose occupied region is `region`. `frame_seconds` is the simulated
  // time since the last frame, for easing.
  View view(const Scene& scene, const State& state, const OccupiedRegion& region, const PixelRect& rect, int margin,
            double frame_seconds);

 private:
  CameraMode mode_;
  bool started_ = false;
  View current_;
};

}  // namespace tubeswarm
