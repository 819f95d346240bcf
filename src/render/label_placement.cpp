#include "render/label_placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tubeswarm {

namespace {
constexpr int kRingDirections = 16;  // directions tried on each ring: every 22.5 degrees
}  // namespace

TakenPixels::TakenPixels(const PixelRect& window, const PixelRect& allowed)
    : window_(window), allowed_(allowed), mask_(static_cast<size_t>(std::max(0, window.width)) * std::max(0, window.height), 0) {
  for (int y = window_.y; y < window_.y + window_.height; ++y)
    for (int x = window_.x; x < window_.x + window_.width; ++x)
      if (x < allowed_.x || x >= allowed_.x + allowed_.width || y < allowed_.y || y >= allowed_.y + allowed_.height)
        take(x, y);
}

void TakenPixels::take(int x, int y) {
  if (x < window_.x || x >= window_.x + window_.width || y < window_.y || y >= window_.y + window_.height) return;
  mask_[static_cast<size_t>(y - window_.y) * window_.width + (x - window_.x)] = 1;
  stale_ = true;
}

bool TakenPixels::taken(int x, int y) const {
  if (x < window_.x || x >= window_.x + window_.width || y < window_.y || y >= window_.y + window_.height) return true;
  return mask_[static_cast<size_t>(y - window_.y) * window_.width + (x - window_.x)] != 0;
}

// Pixel (x, y) has its centre at (x + 0.5, y + 0.5): a box holds the pixels from ceil(x0 - 0.5) to
// ceil(x1 - 0.5) - 1, and likewise down.
void TakenPixels::take_box(const PixelBox& box) {
  const int xa = static_cast<int>(std::ceil(box.x0 - 0.5)), xb = static_cast<int>(std::ceil(box.x1 - 0.5));
  const int ya = static_cast<int>(std::ceil(box.y0 - 0.5)), yb = static_cast<int>(std::ceil(box.y1 - 0.5));
  for (int y = std::max(ya, window_.y); y < std::min(yb, window_.y + window_.height); ++y)
    for (int x = std::max(xa, window_.x); x < std::min(xb, window_.x + window_.width); ++x) take(x, y);
}

// Scanlines through the pixel centres: each row is inside between pairs of crossings of the outline.
void TakenPixels::take_polygon(const std::vector<Vec2>& outline) {
  const size_t n = outline.size();
  if (n < 3) return;
  std::vector<std::vector<double>> crossings(static_cast<size_t>(window_.height));
  for (size_t k = 0; k < n; ++k) {
    const Vec2 a = outline[k], b = outline[(k + 1) % n];
    if (a.y() == b.y()) continue;
    const double lo = std::min(a.y(), b.y()), hi = std::max(a.y(), b.y());
    // Rows whose centre y + 0.5 lies in [lo, hi): half-open, so a shared vertex counts once.
    const int first = std::max(window_.y, static_cast<int>(std::ceil(lo - 0.5)));
    const int last = std::min(window_.y + window_.height, static_cast<int>(std::ceil(hi - 0.5)));
    for (int y = first; y < last; ++y) {
      const double t = (y + 0.5 - a.y()) / (b.y() - a.y());
      crossings[static_cast<size_t>(y - window_.y)].push_back(a.x() + t * (b.x() - a.x()));
    }
  }
  for (int row = 0; row < window_.height; ++row) {
    std::vector<double>& xs = crossings[static_cast<size_t>(row)];
    std::sort(xs.begin(), xs.end());
    for (size_t k = 0; k + 1 < xs.size(); k += 2)
      take_box({xs[k], window_.y + row + 0.0, xs[k + 1], window_.y + row + 1.0});
  }
}

void TakenPixels::take_polyline(const std::vector<Vec2>& line, double reach) {
  for (size_t k = 0; k + 1 < line.size(); ++k) {
    const Vec2 a = line[k], b = line[k + 1], d = b - a;
    const double dd = d.squaredNorm();
    const int xa = std::max(window_.x, static_cast<int>(std::floor(std::min(a.x(), b.x()) - reach)));
    const int xb = std::min(window_.x + window_.width, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + reach)) + 1);
    const int ya = std::max(window_.y, static_cast<int>(std::floor(std::min(a.y(), b.y()) - reach)));
    const int yb = std::min(window_.y + window_.height, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + reach)) + 1);
    for (int y = ya; y < yb; ++y)
      for (int x = xa; x < xb; ++x) {
        const Vec2 p(x + 0.5, y + 0.5);
        const double t = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
        if ((p - (a + t * d)).norm() <= reach) take(x, y);
      }
  }
}

void TakenPixels::sum() const {
  const int w = window_.width, h = window_.height;
  sums_.assign(static_cast<size_t>(w + 1) * (h + 1), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      sums_[static_cast<size_t>(y + 1) * (w + 1) + x + 1] = mask_[static_cast<size_t>(y) * w + x] +
                                                          sums_[static_cast<size_t>(y) * (w + 1) + x + 1] +
                                                          sums_[static_cast<size_t>(y + 1) * (w + 1) + x] -
                                                          sums_[static_cast<size_t>(y) * (w + 1) + x];
  stale_ = false;
}

bool TakenPixels::free(const PixelBox& box) const {
  const int xa = static_cast<int>(std::ceil(box.x0 - 0.5)), xb = static_cast<int>(std::ceil(box.x1 - 0.5));
  const int ya = static_cast<int>(std::ceil(box.y0 - 0.5)), yb = static_cast<int>(std::ceil(box.y1 - 0.5));
  if (xb <= xa || yb <= ya) return true;
  if (xa < window_.x || xb > window_.x + window_.width || ya < window_.y || yb > window_.y + window_.height) return false;
  if (stale_) sum();
  const int w = window_.width + 1;
  auto at = [&](int x, int y) { return sums_[static_cast<size_t>(y - window_.y) * w + (x - window_.x)]; };
  return at(xb, yb) - at(xa, yb) - at(xb, ya) + at(xa, ya) == 0;
}

std::vector<PixelBox> label_candidates(const Vec2& anchor, const Vec2& away, const Vec2& size, double gap, double step,
                                       int rings) {
  std::vector<PixelBox> out;
  const double start = std::atan2(away.y(), away.x());
  for (int ring = 0; ring <= rings; ++ring) {
    const double radius = gap + ring * step;
    // From `away` outwards on both sides: 0, +22.5, -22.5, +45, ... degrees, 180 last.
    for (int k = 0; k < kRingDirections; ++k) {
      const int side = (k + 1) / 2;
      const double angle = start + (k % 2 == 1 ? 1 : -1) * side * 2.0 * std::numbers::pi / kRingDirections;
      const Vec2 d(std::cos(angle), std::sin(angle));
      // The box's nearest edge `radius` from the anchor along d: its centre that far plus half its extent.
      const double half = 0.5 * (std::abs(d.x()) * size.x() + std::abs(d.y()) * size.y());
      const Vec2 centre = anchor + d * (radius + half);
      out.push_back({centre.x() - 0.5 * size.x(), centre.y() - 0.5 * size.y(), centre.x() + 0.5 * size.x(),
                     centre.y() + 0.5 * size.y()});
    }
  }
  return out;
}

std::optional<PixelBox> place_label(TakenPixels& taken, const std::vector<PixelBox>& candidates, double gap) {
  for (const PixelBox& box : candidates)
    if (taken.free(box)) {
      taken.take_box(box.grown(gap));
      return box;
    }
  return std::nullopt;
}

}  // namespace tubeswarm
