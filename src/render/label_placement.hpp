// Where a text label of a frame goes: the first of its candidate boxes that covers no taken pixel. Taken
// are the tube as drawn (its interior, its walls, its end marks), the HUD's text and bars, the labels
// placed before, and everything outside the panel. The pixels are a mask over a window of the frame, and
// a summed-area table over it answers "is this box free?" in four lookups.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "base/geometry.hpp"
#include "render/camera.hpp"

namespace tubeswarm {

// A box of frame pixels, y down: [x0, x1) x [y0, y1).
struct PixelBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [px]
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  PixelBox grown(double by) const { return {x0 - by, y0 - by, x1 + by, y1 + by}; }
  PixelBox moved(const Vec2& d) const { return {x0 + d.x(), y0 + d.y(), x1 + d.x(), y1 + d.y()}; }
};

class TakenPixels {
 public:
  // A mask of `window`'s pixels, all free; pixels outside `window` and outside `allowed` count as taken.
  TakenPixels(const PixelRect& window, const PixelRect& allowed);

  // Every pixel whose centre lies in the box.
  void take_box(const PixelBox& box);
  // Every pixel whose centre lies inside the closed polygon `outline` (even-odd rule).
  void take_polygon(const std::vector<Vec2>& outline);
  // Every pixel whose centre lies within `reach` of the polyline.
  void take_polyline(const std::vector<Vec2>& line, double reach);

  bool taken(int x, int y) const;
  // No pixel whose centre lies in the box is taken (nor is any outside the window).
  bool free(const PixelBox& box) const;

 private:
  void take(int x, int y);
  void sum() const;

  PixelRect window_, allowed_;
  std::vector<std::uint8_t> mask_;      // window_.width x window_.height, row 0 first
  mutable std::vector<int> sums_;       // (width + 1) x (height + 1): taken pixels above and left
  mutable bool stale_ = true;
};

// Boxes of `size` to try for a label of the point `anchor`, nearest first: beside it in the direction
// `away` (a unit vector in pixels), then on rings of growing radius round it, `rings` of them, each
// `step` px further out. Each box keeps `gap` px between its edge and the anchor.
std::vector<PixelBox> label_candidates(const Vec2& anchor, const Vec2& away, const Vec2& size, double gap, double step,
                                       int rings);

// The first candidate that is free, which is then taken (grown by `gap`) so that later labels keep off
// it; nothing if every candidate covers a taken pixel.
std::optional<PixelBox> place_label(TakenPixels& taken, const std::vector<PixelBox>& candidates, double gap);

}  // namespace tubeswarm
