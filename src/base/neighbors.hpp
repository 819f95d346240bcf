// Uniform grid over robot positions for neighbour queries: pairs within a radius and nearest neighbours.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "base/geometry.hpp"

namespace tubeswarm {

class NeighborGrid {
 public:
  // Index the given robots (columns of pos) with cells of at least `cell` metres.
  void build(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots, double cell);

  // Calls visit(j, distance) for every indexed robot j != i within `radius` of p_i, in a fixed order
  // (cells row by row, robots by index within a cell).
  template <class Visit>
  void for_each_within(int i, double radius, Visit&& visit) const {
    for_each_near(pos_->col(i), radius, i, visit);
  }
  // The same around any point p, leaving out robot `skip` (-1: none).
  template <class Visit>
  void for_each_near(const Vec2& p, double radius, int skip, Visit&& visit) const {
    for_each_near_squared(p, radius, skip, [&](int j, double d2) { visit(j, std::sqrt(d2)); });
  }
  // The same, passing the squared distance (no square root for sums that need none, such as kernels).
  template <class Visit>
  void for_each_near_squared(const Vec2& p, double radius, int skip, Visit&& visit) const;
  // Calls visit(j, squared distance) once for each pair {i, j} within `radius` over all i: robot i sees the
  // robots after it in its own cell and every robot of the cells after its own (row by row), so that every
  // pair is met from exactly one of its two ends.
  template <class Visit>
  void for_each_later_within_squared(int i, double radius, Visit&& visit) const;
  // The positions the grid indexes (build's `pos`).
  const Eigen::Matrix2Xd& positions() const { return *pos_; }
  // Distance from robot i to its nearest indexed neighbour (infinity when it is alone).
  double nearest_distance(int i) const;

  // The cells as compressed rows, for loops that walk them directly: the robots of cell (x, y) are
  // items()[cell_begin(x, y) .. cell_begin(x, y) + count), by index, and the cells of a row follow each other,
  // so cells x0..x1 of row y are the one run items()[cell_begin(x0, y) .. cell_begin(x1 + 1, y)).
  const std::vector<int>& items() const { return items_; }
  int cell_begin(int x, int y) const { return cell_start_[static_cast<size_t>(y) * nx_ + x]; }
  int columns() const { return nx_; }
  int rows() const { return ny_; }
  double cell_size() const { return cell_; }  // [m], at least build's `cell`
  int cell_x(double x) const;  // the cell column of x, clamped to the grid
  int cell_y(double y) const;

 private:

  const Eigen::Matrix2Xd* pos_ = nullptr;
  Vec2 origin_ = Vec2::Zero();
  double cell_ = 1.0;  // [m]
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_;  // compressed rows: cell c holds items_[cell_start_[c] .. [c + 1])
  std::vector<int> items_;       // robot indices, ordered by cell then by index
  std::vector<int> cell_of_, fill_;  // build's scratch, kept to avoid allocating every step
};

template <class Visit>
void NeighborGrid::for_each_near_squared(const Vec2& p, double radius, int skip, Visit&& visit) const {
  const double r2 = radius * radius;
  const int x0 = cell_x(p.x() - radius), x1 = cell_x(p.x() + radius);
  const int y0 = cell_y(p.y() - radius), y1 = cell_y(p.y() + radius);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const size_t c = static_cast<size_t>(y) * nx_ + x;
      for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const int j = items_[k];
        if (j == skip) continue;
        const double d2 = (pos_->col(j) - p).squaredNorm();
        if (d2 <= r2) visit(j, d2);
      }
    }
  }
}

template <class Visit>
void NeighborGrid::for_each_later_within_squared(int i, double radius, Visit&& visit) const {
  const Vec2 p = pos_->col(i);
  const double r2 = radius * radius;
  const int cx = cell_x(p.x()), cy = cell_y(p.y());
  const int x0 = cell_x(p.x() - radius), x1 = cell_x(p.x() + radius), y1 = cell_y(p.y() + radius);
  for (int y = cy; y <= y1; ++y) {
    for (int x = (y == cy ? cx : x0); x <= x1; ++x) {
      const size_t c = static_cast<size_t>(y) * nx_ + x;
      const bool own = x == cx && y == cy;  // items of a cell are in increasing robot index
      for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const int j = items_[k];
        if (own && j <= i) continue;
        const double d2 = (pos_->col(j) - p).squaredNorm();
        if (d2 <= r2) visit(j, d2);
      }
    }
  }
}

}  // namespace tubeswarm
