#include "engine/density.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/parallel.hpp"

namespace tubeswarm {

namespace {

constexpr double kMinNormaliser = 1e-12;  // [m^3] A below this: R_O has no extent, rho_d is undefined
// Quadrature of the L2 error: cells of two bandwidths with 4 Gauss-Legendre points per direction; the
// 4-point rule's error term, f^(8) w^9 (4!)^4 / (9 (8!)^3), is about 3e-5 of a Gaussian of width h there.
constexpr double kBandwidthsPerCell = 2.0;
constexpr int kGaussPoints = 4;
constexpr double kGaussNodes[kGaussPoints] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                              0.8611363115940526};
constexpr double kGaussWeights[kGaussPoints] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                                0.3478548451374538};

}  // namespace

bool OccupiedRegion::contains(const Tube& tube, double l) const {
  if (!tube.closed()) return l >= l_b && l <= l_f;
  const double offset = tube.curve().wrap(l - l_b);
  return offset <= l_f - l_b;
}

OccupiedRegion occupied_region(const Tube& tube, std::vector<double>& l) {
  OccupiedRegion r;
  if (l.empty()) return r;
  if (!tube.closed()) {
    const auto [lo, hi] = std::minmax_element(l.begin(), l.end());
    r.l_b = *lo;
    r.l_f = *hi;
  } else {
    // The occupied arc is the loop minus its largest empty gap.
    for (double& v : l) v = tube.curve().wrap(v);
    std::sort(l.begin(), l.end());
    double gap = l.front() + tube.length() - l.back();
    size_t after = 0;
    for (size_t k = 1; k < l.size(); ++k)
      if (l[k] - l[k - 1] > gap) {
        gap = l[k] - l[k - 1];
        after = k;
      }
    r.l_b = l[after];
    r.l_f = r.l_b + (tube.length() - gap);
  }
  r.A = tube.flow_integral(r.l_b, r.l_f);
  return r;
}

DensitySample kernel_density(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots,
                             const Vec2& p, double h) {
  DensitySample out;
  if (robots.empty()) return out;
  const double inv_2h2 = 1.0 / (2.0 * h * h);
  double sum = 0.0;
  Vec2 grad = Vec2::Zero();
  for (int j : robots) {
    const Vec2 d = p - pos.col(j);
    const double w = std::exp(-d.squaredNorm() * inv_2h2);
    sum += w;
    grad -= w * d;
  }
  const double norm = 1.0 / (2.0 * std::numbers::pi * static_cast<double>(robots.size()) * h * h);
  out.rho = norm * sum;
  out.grad = norm * grad / (h * h);
  return out;
}

namespace {

// Chunks of the robot list whose pair sums are kept apart: fixed, so that results do not depend on threads.
constexpr int kDensityChunks = 4;

// rho_hat with a cutoff: each pair {i, j} within the radius once, from the end the grid shows it to. Robot
// i's chunk keeps the pair's kernel for both robots: sums over the chunk's pairs, then over the chunks in
// order, in the same sequence whatever the thread count.
void kernel_density_pairs(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots, double inv_2h2,
                          const KernelNeighbours& neighbours, int threads, std::vector<double>& rho,
                          Eigen::Matrix2Xd& grad, std::vector<double>& scratch) {
  const size_t n = static_cast<size_t>(pos.cols()), stride = 3 * n;  // per chunk: rho, grad x, grad y
  if (scratch.size() < kDensityChunks * stride) scratch.resize(kDensityChunks * stride);
  const size_t per_chunk = (robots.size() + kDensityChunks - 1) / kDensityChunks;
  auto chunk = [&](size_t c) {
    double* part = scratch.data() + c * stride;
    for (int i : robots) part[3 * i] = part[3 * i + 1] = part[3 * i + 2] = 0.0;
    const size_t end = std::min(robots.size(), (c + 1) * per_chunk);
    for (size_t k = c * per_chunk; k < end; ++k) {
      const int i = robots[k];
      const Vec2 p = pos.col(i);
      neighbours.grid->for_each_later_within_squared(i, neighbours.radius, [&](int j, double d2) {
        const double w = std::exp(-d2 * inv_2h2);
        const Vec2 d = p - pos.col(j);
        part[3 * i] += w;
        part[3 * j] += w;
        part[3 * i + 1] -= w * d.x();
        part[3 * i + 2] -= w * d.y();
        part[3 * j + 1] += w * d.x();
        part[3 * j + 2] += w * d.y();
      });
    }
  };
  parallel_for(threads, kDensityChunks, chunk, robots.size());
  parallel_for(threads, robots.size(), [&](size_t k) {
    const int i = robots[k];
    double sum = 1.0, gx = 0.0, gy = 0.0;  // the robot's own kernel first, then the chunks in order
    for (int c = 0; c < kDensityChunks; ++c) {
      const double* part = scratch.data() + c * stride;
      sum += part[3 * i];
      gx += part[3 * i + 1];
      gy += part[3 * i + 2];
    }
    rho[i] = sum;
    grad.col(i) = Vec2(gx, gy);
  });
}

// Four doubles at a time through GCC's vector extensions: one AVX2 register, or two SSE2 ones (the baseline
// our binaries target), with the same IEEE operations lane by lane either way, so the same bits.
// Vectors go by reference: passed by value without AVX, their ABI would differ between the two builds.
typedef double Lanes __attribute__((vector_size(32)));
typedef long long LaneBits __attribute__((vector_size(32)));
typedef double UnalignedLanes __attribute__((vector_size(32), aligned(8), may_alias));

[[gnu::always_inline]] inline void load_lanes(Lanes& v, const double* p) {
  v = *reinterpret_cast<const UnalignedLanes*>(p);
}
[[gnu::always_inline]] inline void store_lanes(double* p, const Lanes& v) { *reinterpret_cast<UnalignedLanes*>(p) = v; }

// exp(x) for x <= 0, four at a time: x = k ln 2 + r with |r| <= ln 2 / 2 (Cody and Waite's two-part ln 2,
// whose high part times k is exact), exp(r) by its Taylor polynomial of degree 10, whose remainder is at most
// |r|^11 / 11! e^|r| = 3.1e-13 of exp(r), evaluated by Estrin's scheme (independent halves: 5 dependent steps
// instead of Horner's 10, which set the pace), and 2^k put into the exponent's bits. Below -700 (kernels past any
// cutoff of interest) x is clamped there. No fused multiply-adds (the AVX2 clone is not given FMA), so that
// every x86-64 rounds the same.
[[gnu::always_inline]] inline void exp_lanes(Lanes& x) {
  const Lanes lowest = {-700.0, -700.0, -700.0, -700.0};
  x = x < lowest ? lowest : x;
  const double magic = 0x1.8p52;  // adding it rounds to an integer held in the low bits of the sum
  const Lanes shifted = x * 1.4426950408889634 + magic;
  const Lanes k = shifted - magic;
  const Lanes r = (x - k * 0.6931471803691238) - k * 1.9082149292705877e-10;
  // sum_k r^k / k! = (1 + r + r^2/2 + r^3/6) + r^4 (1/24 + ... + r^3/5040) + r^8 (1/8! + r/9! + r^2/10!)
  const Lanes r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const Lanes p01 = r + 1.0, p23 = r * (1.0 / 6.0) + 0.5, p45 = r * (1.0 / 120.0) + 1.0 / 24.0;
  const Lanes p67 = r * (1.0 / 5040.0) + 1.0 / 720.0, p89 = r * (1.0 / 362880.0) + 1.0 / 40320.0;
  const Lanes p03 = p23 * r2 + p01, p47 = p67 * r2 + p45, p810 = r2 * (1.0 / 3628800.0) + p89;
  const Lanes p = (p810 * r8 + p47 * r4) + p03;
  // Vector casts reinterpret the bits (GCC and clang), without aliasing a double through an integer.
  const Lanes magic_lanes = {magic, magic, magic, magic};
  const LaneBits two_to_k = (((LaneBits)shifted - (LaneBits)magic_lanes) + 1023) << 52;
  x = p * (Lanes)two_to_k;
}

// The robots in the grid's order: positions, and per chunk the partial sums of rho, grad x and grad y.
struct RunSums {
  const double* xs;
  const double* ys;
  double* sum;
  double* gx;
  double* gy;
};

// Four kernels of robot k's run from j on (lanes past the cutoff or past the run masked to 0), added to the
// run's robots and to k's lane sums.
[[gnu::always_inline]] inline void add_four(const RunSums& t, int j, int valid, const Lanes& px, const Lanes& py,
                                            const Lanes& r2, double inv_2h2, Lanes& s, Lanes& sx, Lanes& sy) {
  Lanes x, y;
  if (valid == 4) {
    load_lanes(x, t.xs + j);
    load_lanes(y, t.ys + j);
  } else {  // the run's last 1 to 3 robots: nothing past the run is read or written
    x = px;
    y = py;
    for (int v = 0; v < valid; ++v) {
      x[v] = t.xs[j + v];
      y[v] = t.ys[j + v];
    }
  }
  const Lanes dx = px - x, dy = py - y;
  const Lanes d2 = dx * dx + dy * dy;
  LaneBits within = d2 <= r2;
  for (int v = valid; v < 4; ++v) within[v] = 0;
  Lanes w = -inv_2h2 * d2;
  exp_lanes(w);
  w = (Lanes)((LaneBits)w & within);
  s += w;
  sx -= w * dx;
  sy -= w * dy;
  if (valid == 4) {
    Lanes sum, gx, gy;
    load_lanes(sum, t.sum + j);
    load_lanes(gx, t.gx + j);
    load_lanes(gy, t.gy + j);
    store_lanes(t.sum + j, sum + w);
    store_lanes(t.gx + j, gx + w * dx);
    store_lanes(t.gy + j, gy + w * dy);
  } else {
    for (int v = 0; v < valid; ++v) {
      t.sum[j + v] += w[v];
      t.gx[j + v] += w[v] * dx[v];
      t.gy[j + v] += w[v] * dy[v];
    }
  }
}

// Robot k's kernels with the robots in [b, e) of the order: eight at a time in two independent groups, whose
// polynomials overlap in the pipeline, then four, then the rest.
[[gnu::always_inline]] inline void add_run(const RunSums& t, int b, int e, const Lanes& px, const Lanes& py,
                                           const Lanes& r2, double inv_2h2, Lanes& s0, Lanes& s1, Lanes& sx0,
                                           Lanes& sx1, Lanes& sy0, Lanes& sy1) {
  int j = b;
  for (; j + 8 <= e; j += 8) {
    add_four(t, j, 4, px, py, r2, inv_2h2, s0, sx0, sy0);
    add_four(t, j + 4, 4, px, py, r2, inv_2h2, s1, sx1, sy1);
  }
  for (; j < e; j += 4) add_four(t, j, std::min(4, e - j), px, py, r2, inv_2h2, s0, sx0, sy0);
}

// Robots [begin, end) of the grid's order, each with the later robots within its reach: the rest of its own
// cell and the cells to its right in its row, then the cells under its reach in each later row, each a run
// of the order. Compiled twice, with and without AVX2, from this one body.
[[gnu::always_inline]] inline void density_runs_body(const NeighborGrid& grid, const RunSums& t, size_t begin,
                                                     size_t end, double radius, double inv_2h2) {
  const Lanes r2 = {radius * radius, radius * radius, radius * radius, radius * radius};
  for (size_t k = begin; k < end; ++k) {
    const double px = t.xs[k], py = t.ys[k];
    const Lanes pxv = {px, px, px, px}, pyv = {py, py, py, py};
    Lanes s0 = {0.0, 0.0, 0.0, 0.0}, s1 = s0, sx0 = s0, sx1 = s0, sy0 = s0, sy1 = s0;
    const int cy = grid.cell_y(py);
    const int x0 = grid.cell_x(px - radius), x1 = grid.cell_x(px + radius), y1 = grid.cell_y(py + radius);
    // cell x1 + 1 of a row's last: the next row's first
    add_run(t, static_cast<int>(k) + 1, grid.cell_begin(x1 + 1, cy), pxv, pyv, r2, inv_2h2, s0, s1, sx0, sx1, sy0,
            sy1);
    for (int y = cy + 1; y <= y1; ++y)
      add_run(t, grid.cell_begin(x0, y), grid.cell_begin(x1 + 1, y), pxv, pyv, r2, inv_2h2, s0, s1, sx0, sx1, sy0,
              sy1);
    const Lanes s = s0 + s1, sx = sx0 + sx1, sy = sy0 + sy1;
    t.sum[k] += (s[0] + s[1]) + (s[2] + s[3]);
    t.gx[k] += (sx[0] + sx[1]) + (sx[2] + sx[3]);
    t.gy[k] += (sy[0] + sy[1]) + (sy[2] + sy[3]);
  }
}

[[gnu::target("avx2")]] void density_runs_avx2(const NeighborGrid& grid, const RunSums& t, size_t begin,
                                               size_t end, double radius, double inv_2h2) {
  density_runs_body(grid, t, begin, end, radius, inv_2h2);
}

void density_runs_portable(const NeighborGrid& grid, const RunSums& t, size_t begin, size_t end, double radius,
                           double inv_2h2) {
  density_runs_body(grid, t, begin, end, radius, inv_2h2);
}

// rho_hat with a cutoff, four kernels at a time: the pairs of kernel_density_pairs, each once from the end
// the grid's row order meets first (density_runs_body). Each kernel is within exp_lanes's error of std::exp's;
// sums are kept per chunk of the grid's order and added in chunk order, so the bits do not depend on the
// threads, nor on whether the CPU has AVX2.
void kernel_density_runs(const Eigen::Matrix2Xd& pos, double inv_2h2, const KernelNeighbours& neighbours,
                         int threads, std::vector<double>& rho, Eigen::Matrix2Xd& grad,
                         std::vector<double>& scratch) {
  const NeighborGrid& grid = *neighbours.grid;
  const std::vector<int>& order = grid.items();
  const size_t n = order.size();
  // scratch: x and y in the grid's order, then per chunk the sums of rho, grad x and grad y in that order.
  if (scratch.size() < (2 + 3 * kDensityChunks) * n) scratch.resize((2 + 3 * kDensityChunks) * n);
  double* xs = scratch.data();
  double* ys = xs + n;
  for (size_t k = 0; k < n; ++k) {
    xs[k] = pos(0, order[k]);
    ys[k] = pos(1, order[k]);
  }
  static const bool avx2 = [] {
    __builtin_cpu_init();  // libgcc's CPU table, which also checks that the OS saves the AVX registers
    return __builtin_cpu_supports("avx2");
  }();
  const bool native = avx2 && !neighbours.portable;
  const size_t per_chunk = (n + kDensityChunks - 1) / kDensityChunks;
  auto chunk = [&](size_t c) {
    double* sum = xs + (2 + 3 * c) * n;
    const RunSums t{xs, ys, sum, sum + n, sum + 2 * n};
    std::fill(sum, sum + 3 * n, 0.0);
    const size_t begin = c * per_chunk, end = std::min(n, (c + 1) * per_chunk);
    if (native)
      density_runs_avx2(grid, t, begin, end, neighbours.radius, inv_2h2);
    else
      density_runs_portable(grid, t, begin, end, neighbours.radius, inv_2h2);
  };
  parallel_for(threads, kDensityChunks, chunk, n);
  parallel_for(threads, n, [&](size_t k) {
    double s = 1.0, sx = 0.0, sy = 0.0;  // the robot's own kernel first, then the chunks in order
    for (int c = 0; c < kDensityChunks; ++c) {
      const double* part = xs + (2 + 3 * c) * n;
      s += part[k];
      sx += part[n + k];
      sy += part[2 * n + k];
    }
    const int i = order[k];
    rho[i] = s;
    grad.col(i) = Vec2(sx, sy);
  });
}

}  // namespace

void kernel_density_at_robots(const Eigen::Matrix2Xd& pos, const std::vector<int>& robots, double h,
                              const KernelNeighbours& neighbours, int threads, std::vector<double>& rho,
                              Eigen::Matrix2Xd& grad, std::vector<double>& scratch) {
  const double inv_2h2 = 1.0 / (2.0 * h * h);
  const double norm = 1.0 / (2.0 * std::numbers::pi * static_cast<double>(robots.size()) * h * h);
  // Every robot's sum starts with its own kernel, exp(0) = 1, then adds the others in a fixed order.
  if (!neighbours.grid && (threads <= 1 || robots.size() < kParallelThreshold)) {
    // Exact, on one thread: each pair once, as w_ij = w_ji. Robot j receives its terms in index order,
    // the same floating-point sums as the per-robot loop below, so both give the same bits.
    for (int i : robots) {
      rho[i] = 1.0;
      grad.col(i).setZero();
    }
    for (size_t a = 0; a < robots.size(); ++a) {
      const int i = robots[a];
      for (size_t b = a + 1; b < robots.size(); ++b) {
        const int j = robots[b];
        const Vec2 d = pos.col(i) - pos.col(j);
        const double w = std::exp(-d.squaredNorm() * inv_2h2);
        rho[i] += w;
        rho[j] += w;
        grad.col(i) -= w * d;
        grad.col(j) += w * d;
      }
    }
  } else if (neighbours.grid && neighbours.vectorised) {
    kernel_density_runs(pos, inv_2h2, neighbours, threads, rho, grad, scratch);
  } else if (neighbours.grid) {
    kernel_density_pairs(pos, robots, inv_2h2, neighbours, threads, rho, grad, scratch);
  } else {
    parallel_for(threads, robots.size(), [&](size_t k) {
      const int i = robots[k];
      const Vec2 p = pos.col(i);
      double sum = 1.0;
      Vec2 g = Vec2::Zero();
      for (int j : robots) {
        if (j == i) continue;
        const Vec2 d = p - pos.col(j);
        const double w = std::exp(-d.squaredNorm() * inv_2h2);
        sum += w;
        g -= w * d;
      }
      rho[i] = sum;
      grad.col(i) = g;
    });
  }
  for (int i : robots) {
    rho[i] *= norm;
    grad.col(i) *= norm / (h * h);
  }
}

DensitySample desired_density(const Tube& tube, const OccupiedRegion& region, const Curvilinear& q,
                              const CurveFrame& frame) {
  DensitySample out;
  if (region.A < kMinNormaliser || !region.contains(tube, q.l)) return out;
  const Jet rc = tube.r_c(q.l);
  out.rho = rc.value / region.A;
  out.grad = (rc.slope / region.A) * Tube::grad_l(frame, q.lambda);
  return out;
}

namespace {

// The robots near one quadrature cell of a cross-section, as offsets from the cell's centre: gathered once
// per cell, so that each of its points' kernel sums is a vectorised pass over them. Per thread, never shrinking.
struct CellNeighbours {
  std::vector<double> dx, dy, d2;  // d2: one point's squared distances, scratch
  std::vector<float> w;            // its kernels' exponents, then the kernels, scratch
};

// sum_j exp(-|p - p_j|^2 / (2 h^2)) over the gathered robots within sqrt(r2) of p = centre + offset n. The
// exponentials are Eigen's packet exp in single precision, four at a time: the exponent, at most
// kErrorCutoff^2 / 2 = 18, rounded to float and exp's own error make each kernel's relative error at most
// 18 * 2^-24 + 2^-23 = 1.2e-6, so the error's integrand moves by at most 1.2e-6 rho_hat: the density error
// by at most 1.2e-6 of ||rho_hat||, below the quadrature's 3e-5 of a kernel. Nothing but this metric
// reads it; the controller's KDE stays in double precision.
double cell_kernel_sum(CellNeighbours& near, const Vec2& normal, double offset, double inv_2h2, double r2) {
  const Eigen::Index m = static_cast<Eigen::Index>(near.dx.size());
  const Eigen::Map<const Eigen::ArrayXd> dx(near.dx.data(), m), dy(near.dy.data(), m);
  Eigen::Map<Eigen::ArrayXd> d2(near.d2.data(), m);
  Eigen::Map<Eigen::ArrayXf> w(near.w.data(), m);
  d2 = (dx + offset * normal.x()).square() + (dy + offset * normal.y()).square();
  for (Eigen::Index k = 0; k < m; ++k) w[k] = static_cast<float>(-inv_2h2 * d2[k]);
  w = w.exp();  // float to float: vectorised (a cast inside the expression is not)
  double sum = 0.0;  // kernels past the cutoff are dropped after the exp: Eigen's select is not vectorised
  for (Eigen::Index k = 0; k < m; ++k) sum += d2[k] <= r2 ? static_cast<double>(w[k]) : 0.0;
  return sum;
}

}  // namespace

double density_l2_error(const Tube& tube, const OccupiedRegion& region, const std::vector<int>& robots, double h,
                        const NeighborGrid& grid, int threads, std::vector<double>& scratch) {
  const double span = region.l_f - region.l_b;
  if (robots.empty() || region.A < kMinNormaliser) return 0.0;
  const double cell = h * kBandwidthsPerCell;
  const int nl = std::max(1, static_cast<int>(std::ceil(span / cell)));
  const double dl = span / nl;
  const double inv_2h2 = 1.0 / (2.0 * h * h), cutoff = kErrorCutoff * h;
  const double norm = 1.0 / (2.0 * std::numbers::pi * static_cast<double>(robots.size()) * h * h);
  const Eigen::Matrix2Xd& pos = grid.positions();
  // One partial sum per l-node, reduced in order afterwards: the same result on any number of threads.
  const size_t nodes = static_cast<size_t>(nl) * kGaussPoints;
  if (nodes > scratch.capacity()) scratch.reserve(std::max(nodes, 2 * scratch.capacity()));
  scratch.assign(nodes, 0.0);
  parallel_for(threads, scratch.size(), [&](size_t node) {
    const int a = static_cast<int>(node) / kGaussPoints, ga = static_cast<int>(node) % kGaussPoints;
    const double l = region.l_b + dl * (a + 0.5 + 0.5 * kGaussNodes[ga]);
    const double wl = 0.5 * dl * kGaussWeights[ga];
    const CurveFrame f = tube.frame(l);
    const double ru = tube.r_u(l).value, rd = tube.r_d(l).value;
    const double rho_d = tube.r_c(l).value / region.A;
    const int nm = std::max(1, static_cast<int>(std::ceil((ru + rd) / cell)));
    const double dm = (ru + rd) / nm;
    thread_local CellNeighbours per_thread;
    CellNeighbours& near = per_thread;  // one TLS lookup per section
    if (near.d2.size() < robots.size()) {
      near.dx.reserve(robots.size());
      near.dy.reserve(robots.size());
      near.d2.resize(robots.size());
      near.w.resize(robots.size());
    }
    double sum = 0.0;
    for (int b = 0; b < nm; ++b) {
      // The cell's 4 points lie within dm / 2 of its centre.
      const double mid = -rd + dm * (b + 0.5);
      const Vec2 centre = f.point + mid * f.normal;
      near.dx.clear();
      near.dy.clear();
      grid.for_each_near_squared(centre, cutoff + 0.5 * dm, -1, [&](int j, double) {
        near.dx.push_back(centre.x() - pos(0, j));
        near.dy.push_back(centre.y() - pos(1, j));
      });
      for (int gb = 0; gb < kGaussPoints; ++gb) {
        const double offset = 0.5 * dm * kGaussNodes[gb], lambda = mid + offset;
        const double w = wl * 0.5 * dm * kGaussWeights[gb] * (1.0 - f.curvature * lambda);
        const double e = norm * cell_kernel_sum(near, f.normal, offset, inv_2h2, cutoff * cutoff) - rho_d;
        sum += w * e * e;
      }
    }
    scratch[node] = sum;
  });
  double total = 0.0;
  for (double v : scratch) total += v;
  return std::sqrt(total);
}

}  // namespace tubeswarm
