// The density layer's field computed on the CPU: rho_hat(p) = 1/(2 pi N h^2) sum_j exp(-|p - p_j|^2 / (2 h^2))
// at the centres of a grid of texels, by linear binning of the robots onto the grid and a separable Gaussian
// convolution of the bins (docs/rendering.md derives its error against the exact sum, at most
// delta^2 / (4 h^2) of a kernel's peak per kernel for texels delta apart).
#pragma once

#include <vector>

#include <Eigen/Core>
#include "render/camera.hpp"

namespace tubeswarm {

class DensityGrid {
 public:
  // rho_hat of the robots `active` of `pos` at the centres of nx x ny texels over `seen`, each kernel cut
  // at `reach` (a square of half-size reach) as the GPU's quads were.
  void compute(const Eigen::Matrix2Xd& pos, const std::vector<int>& active, double h, double reach,
               const Bounds& seen, int nx, int ny);

  // The texels that may hold mass: columns [x0, x0 + width), rows [y0, y0 + height), row by row in `field`;
  // every texel outside is 0. Row 0 is seen.lo.y().
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<float> field;  // [1/m^2] width x height

 private:
  std::vector<float> bins_;       // robots' weights binned linearly, over the grid padded by the reach
  std::vector<float> rows_;       // the bins convolved along x, per padded row
  std::vector<char> row_used_;    // padded rows holding any bin
  std::vector<float> taps_x_, taps_y_;  // the kernel's 1-D factors at 0, 1, ... texels
};

}  // namespace tubeswarm
