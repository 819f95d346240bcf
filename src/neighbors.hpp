// Uniform grid over robot positions for neighbour queries: pairs within a radius and nearest neighbours.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "geometry.hpp"

namespace tubeswarm {

class NeighborGrid {
 public:
  // Index the given robots (columns of pos) with cells of at least `cell` metres.
  void build(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots, double cell);

  // Calls visit(j, distance) for every indexed robot j != i within `radius` (<= the cell size) of p_i.
  template <class Visit>
  void for_each_within(int i, double radius, Visit&& visit) const;
  // Distance from robot i to its nearest indexed neighbour (infinity when it is alone).
  double nearest_distance(int i) const;

 private:
  int cell_x(double x) const;
  int cell_y(double y) const;

  const Eigen::Matrix2Xd* pos_ = nullptr;
  Vec2 origin_ = Vec2::Zero();
  double cell_ = 1.0;  // [m]
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_;  // compressed rows: cell c holds items_[cell_start_[c] .. [c + 1])
  std::vector<int> items_;       // robot indices, ordered by cell then by index
};

template <class Visit>
void NeighborGrid::for_each_within(int i, double radius, Visit&& visit) const {
  const Vec2 p = pos_->col(i);
  const int x0 = cell_x(p.x() - radius), x1 = cell_x(p.x() + radius);
  const int y0 = cell_y(p.y() - radius), y1 = cell_y(p.y() + radius);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const size_t c = static_cast<size_t>(y) * nx_ + x;
      for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const int j = items_[k];
        if (j == i) continue;
        const double d = (pos_->col(j) - p).norm();
        if (d <= radius) visit(j, d);
      }
    }
  }
}

}  // namespace tubeswarm
