#include "base/neighbors.hpp"

#include <algorithm>
#include <cmath>

namespace tubeswarm {

namespace {

// v.assign(n, value), reserving at least `bound` the first time: a grid whose cells are bounded then
// never reallocates as the swarm spreads.
template <class T>
void assign_reserved(std::vector<T>& v, size_t n, size_t bound, const T& value) {
  if (n > v.capacity()) v.reserve(std::max({n, bound, 2 * v.capacity()}));
  v.assign(n, value);
}

constexpr double kCellsPerRobot = 4.0;  // sparse swarms get larger cells, bounding the grid's memory
constexpr size_t kBruteForceRobots = 64;  // up to this many, a scan of all robots beats the ring search
}

int NeighborGrid::cell_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / cell_)), 0, nx_ - 1);
}
int NeighborGrid::cell_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y()) / cell_)), 0, ny_ - 1);
}

void NeighborGrid::build(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots, double cell) {
  pos_ = &pos;
  items_.clear();
  if (robots.empty()) {
    nx_ = ny_ = 1;
    assign_reserved(cell_start_, 2, 2, 0);
    return;
  }
  Vec2 lo = pos.col(robots[0]), hi = lo;
  for (int i : robots) {
    lo = lo.cwiseMin(pos.col(i));
    hi = hi.cwiseMax(pos.col(i));
  }
  const Vec2 size = hi - lo;
  const double max_cells = kCellsPerRobot * robots.size() + 1.0;
  // Cells no smaller than the area or either extent over max_cells allows: nx ny <= 3 max_cells + 1 even
  // when the robots stand in a line (a tiny `cell` could otherwise ask for billions).
  cell_ = std::max({cell, std::sqrt(size.x() * size.y() / max_cells), std::max(size.x(), size.y()) / max_cells});
  origin_ = lo;
  nx_ = static_cast<int>(size.x() / cell_) + 1;
  ny_ = static_cast<int>(size.y() / cell_) + 1;
  // nx ny <= max_cells + nx + ny + 1 by the choice of the cell size, and nx, ny <= max_cells + 1.
  const size_t cells = static_cast<size_t>(nx_) * ny_;
  assign_reserved(cell_start_, cells + 1, static_cast<size_t>(max_cells) + nx_ + ny_ + 2, 0);
  cell_of_.resize(robots.size());
  for (size_t k = 0; k < robots.size(); ++k) {
    const Vec2 p = pos.col(robots[k]);
    cell_of_[k] = cell_y(p.y()) * nx_ + cell_x(p.x());
    ++cell_start_[cell_of_[k] + 1];
  }
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  items_.resize(robots.size());
  if (fill_.capacity() < cell_start_.size()) fill_.reserve(cell_start_.capacity());
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t k = 0; k < robots.size(); ++k) items_[fill_[cell_of_[k]]++] = robots[k];
}

double NeighborGrid::nearest_distance(int i) const {
  // The least squared distance, one square root at the end: sqrt is monotone and correctly rounded, so
  // sqrt(min d^2) is min |d|, bit for bit, without a square root per pair.
  const Vec2 p = pos_->col(i);
  if (items_.size() <= kBruteForceRobots) {
    double best2 = INFINITY;
    for (int j : items_)
      if (j != i) best2 = std::min(best2, (pos_->col(j) - p).squaredNorm());
    return std::sqrt(best2);
  }
  // Ring search: robots outside ring r are at least r cells away.
  const int cx = cell_x(p.x()), cy = cell_y(p.y());
  double best2 = INFINITY;
  for (int r = 0; r <= std::max(nx_, ny_); ++r) {
    for (int y = std::max(0, cy - r); y <= std::min(ny_ - 1, cy + r); ++y) {
      for (int x = std::max(0, cx - r); x <= std::min(nx_ - 1, cx + r); ++x) {
        if (std::abs(x - cx) != r && std::abs(y - cy) != r) continue;
        const size_t c = static_cast<size_t>(y) * nx_ + x;
        for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
          if (items_[k] != i) best2 = std::min(best2, (pos_->col(items_[k]) - p).squaredNorm());
      }
    }
    if (std::sqrt(best2) <= r * cell_) break;
  }
  return std::sqrt(best2);
}

}  // namespace tubeswarm
