#include "render/density_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tubeswarm {

void DensityGrid::compute(const Eigen::Matrix2Xd& pos, const std::vector<int>& active, double h, double reach,
                          const Bounds& seen, int nx, int ny) {
  width = height = 0;
  if (active.empty() || nx <= 0 || ny <= 0) return;
  const double dx = (seen.hi.x() - seen.lo.x()) / nx, dy = (seen.hi.y() - seen.lo.y()) / ny;  // [m] texels
  const int rx = static_cast<int>(std::ceil(reach / dx)), ry = static_cast<int>(std::ceil(reach / dy));  // [texels] the cut
  const int px = nx + 2 * rx, py = ny + 2 * ry;  // the padded grid: robots up to the reach outside count
  // exp(-(x^2 + y^2) / (2 h^2)) = exp(-x^2 / (2 h^2)) exp(-y^2 / (2 h^2)), the weight 1 / (2 pi N h^2) in x.
  const double weight = 1.0 / (2.0 * std::numbers::pi * static_cast<double>(active.size()) * h * h);
  taps_x_.resize(static_cast<size_t>(rx) + 1);
  taps_y_.resize(static_cast<size_t>(ry) + 1);
  for (int k = 0; k <= rx; ++k) taps_x_[k] = static_cast<float>(weight * std::exp(-0.5 * (k * dx) * (k * dx) / (h * h)));
  for (int k = 0; k <= ry; ++k) taps_y_[k] = static_cast<float>(std::exp(-0.5 * (k * dy) * (k * dy) / (h * h)));

  // Linear binning: a robot's unit weight split between the four texel centres around it, bilinearly.
  bins_.assign(static_cast<size_t>(px) * py, 0.0f);
  row_used_.assign(static_cast<size_t>(py), 0);
  int lo_x = px, hi_x = -1;
  for (int i : active) {
    const double u = (pos(0, i) - seen.lo.x()) / dx - 0.5 + rx, v = (pos(1, i) - seen.lo.y()) / dy - 0.5 + ry;
    if (!(u >= 0.0 && v >= 0.0 && u < px - 1 && v < py - 1)) continue;  // farther than the reach from every texel
    const int bx = static_cast<int>(u), by = static_cast<int>(v);
    const float fx = static_cast<float>(u - bx), fy = static_cast<float>(v - by);
    float* b = &bins_[static_cast<size_t>(by) * px + bx];
    b[0] += (1 - fx) * (1 - fy);
    b[1] += fx * (1 - fy);
    b[px] += (1 - fx) * fy;
    b[px + 1] += fx * fy;
    row_used_[by] = row_used_[by + 1] = 1;
    lo_x = std::min(lo_x, bx);
    hi_x = std::max(hi_x, bx + 1);
  }
  if (hi_x < 0) return;
  // A bin in padded column b reaches the texels x with |x + rx - b| <= rx; likewise for rows.
  x0 = std::max(0, lo_x - 2 * rx);
  const int x1 = std::min(nx, hi_x + 1);
  int lo_y = py, hi_y = -1;
  for (int b = 0; b < py; ++b) {
    if (!row_used_[b]) continue;
    lo_y = std::min(lo_y, b);
    hi_y = b;
  }
  y0 = std::max(0, lo_y - 2 * ry);
  const int y1 = std::min(ny, hi_y + 1);
  width = x1 - x0;
  height = y1 - y0;
  if (width <= 0 || height <= 0) {
    width = height = 0;
    return;
  }

  // Along x, the used rows only: rows_[b][x - x0] = sum_k taps_x[|k|] bins[b][x + rx + k].
  rows_.resize(static_cast<size_t>(py) * width);
  for (int b = lo_y; b <= hi_y; ++b) {
    if (!row_used_[b]) continue;
    float* out = &rows_[static_cast<size_t>(b) * width];
    const float* in = &bins_[static_cast<size_t>(b) * px + x0 + rx];
    std::fill(out, out + width, 0.0f);
    for (int k = -rx; k <= rx; ++k) {
      const float t = taps_x_[std::abs(k)];
      const float* s = in + k;
      for (int x = 0; x < width; ++x) out[x] += t * s[x];
    }
  }
  // Along y: each used padded row b adds into the texel rows y with |y + ry - b| <= ry.
  field.assign(static_cast<size_t>(width) * height, 0.0f);
  for (int b = lo_y; b <= hi_y; ++b) {
    if (!row_used_[b]) continue;
    const float* in = &rows_[static_cast<size_t>(b) * width];
    for (int y = std::max(y0, b - 2 * ry); y <= std::min(y1 - 1, b); ++y) {
      const float t = taps_y_[std::abs(b - y - ry)];
      float* out = &field[static_cast<size_t>(y - y0) * width];
      for (int x = 0; x < width; ++x) out[x] += t * in[x];
    }
  }
}

}  // namespace tubeswarm
