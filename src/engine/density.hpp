// The swarm's density: the Gaussian KDE rho_hat (model.md section 4) and the desired density rho_d over
// the occupied region R_O (section 3), and the tracking error ||rho_hat - rho_d||_L2(R_O) (section 7).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "base/neighbors.hpp"
#include "tube/tube.hpp"

namespace tubeswarm {

// R_O = union of C(l) for l in [l_b, l_f]; on a loop the shortest arc holding every robot (l_f may
// exceed L then).
struct OccupiedRegion {
  double l_b = 0.0, l_f = 0.0;  // [m]
  double A = 0.0;               // integral of 2 r_c^2 over [l_b, l_f] [m^3]
  bool contains(const Tube& tube, double l) const;
};

struct DensitySample {
  double rho = 0.0;            // [1/m^2]
  Vec2 grad = Vec2::Zero();    // [1/m^3]
};

// From the robots' l (sorted in place on a loop).
OccupiedRegion occupied_region(const Tube& tube, std::vector<double>& l);
inline OccupiedRegion occupied_region(const Tube& tube, std::vector<double>&& l) { return occupied_region(tube, l); }

// rho_hat(p) = 1/(2 pi N h^2) sum_j exp(-|p - p_j|^2 / (2 h^2)) over `robots`, and its gradient.
DensitySample kernel_density(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots,
                             const Vec2& p, double h);

// Which kernels a sum takes: every robot's (grid == nullptr), or those of robots within `radius`, found
// through a grid over the same robots. The normalisation N is always the number of robots.
struct KernelNeighbours {
  const NeighborGrid* grid = nullptr;
  double radius = 0.0;  // [m]
  // With a grid: the same pairs, walked as runs of the grid's rows four at a time, each kernel's exponential
  // a polynomial within kFastKernelError of exp's (controller.kde_method: fast). rho_hat then moves by at
  // most that fraction of itself, and each component of grad rho_hat by at most that fraction of
  // sum_j K_j |p - p_j|_x / (2 pi N h^4) <= (c / h) rho_hat (docs/performance.md).
  bool vectorised = false;
  // With vectorised: SSE2's instructions even where the CPU has AVX2's, which give the same bits (tested).
  bool portable = false;
};

// The relative error of kde_method fast's kernels: the polynomial's remainder, 3.1e-13, and its rounding,
// a few units of 2^-53 (tests/engine/density_test.cpp measures it).
inline constexpr double kFastKernelError = 4e-13;
// ... up to this cutoff [bandwidths]: its exponents are clamped at -700, below -37^2 / 2 = -684.5.
inline constexpr double kFastCutoffLimit = 37.0;

// rho_hat and grad rho_hat at each of the robots themselves, into rho[i] and grad.col(i), on `threads`
// threads. Each robot's sum runs in a fixed order, so the result does not depend on the thread count.
// With a grid, each pair's kernel is computed once and added to both robots, into one of a fixed number of
// partial sums (`scratch`), which are then added in order: the result depends on the chunking, which is
// fixed, and not on the threads.
void kernel_density_at_robots(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots, double h,
                              const KernelNeighbours& neighbours, int threads, std::vector<double>& rho,
                              Eigen::Matrix2Xd& grad, std::vector<double>& scratch);

// rho_d(p) = r_c(l_p) / A inside R_O, 0 outside; grad rho_d = (r_c'(l_p) / A) grad l(p).
DensitySample desired_density(const Tube& tube, const OccupiedRegion& region, const Curvilinear& q,
                              const CurveFrame& frame);

// Kernels farther than this many bandwidths are left out of the L2 error: together they weigh at most
// exp(-kErrorCutoff^2 / 2) = 1.5e-8 of the kernel mass.
inline constexpr double kErrorCutoff = 6.0;

// sqrt(integral over R_O of (rho_hat - rho_d)^2 dA), by Gauss-Legendre quadrature in <l, lambda> with
// dA = (1 - kappa lambda) dl dlambda. `grid` indexes the robots (cells of at least kErrorCutoff h / 2);
// `scratch` holds the quadrature's partial sums.
double density_l2_error(const Tube& tube, const OccupiedRegion& region, const std::vector<int>& robots, double h,
                        const NeighborGrid& grid, int threads, std::vector<double>& scratch);

}  // namespace tubeswarm
