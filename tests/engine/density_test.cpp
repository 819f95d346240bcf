#include "engine/density.hpp"

#include <cmath>
#include <numeric>
#include <utility>

#include <gtest/gtest.h>

namespace tubeswarm {
namespace {

Eigen::Matrix2Xd some_robots() {
  Eigen::Matrix2Xd pos(2, 6);
  pos << 1.0, 2.5, 3.1, 4.0, 6.2, 7.7,  //
      0.3, -1.1, 0.9, 0.0, 1.4, -0.6;
  return pos;
}

TEST(KernelDensity, EqualsTheGaussianSumWrittenOut) {
  const Eigen::Matrix2Xd pos = some_robots();
  const std::vector<int> robots{0, 1, 2, 3, 4, 5};
  const double h = 2.0;
  const Vec2 p(3.3, 0.2);
  double rho = 0.0;
  Vec2 grad = Vec2::Zero();
  for (int j = 0; j < 6; ++j) {
    const double dx = p.x() - pos(0, j), dy = p.y() - pos(1, j);
    const double k = std::exp(-(dx * dx + dy * dy) / (2 * h * h)) / (2 * M_PI * 6 * h * h);
    rho += k;
    grad += k * Vec2(-dx / (h * h), -dy / (h * h));
  }
  const DensitySample s = kernel_density(pos, robots, p, h);
  EXPECT_NEAR(s.rho, rho, 1e-15);
  EXPECT_NEAR((s.grad - grad).norm(), 0.0, 1e-15);
}

TEST(KernelDensity, GradientMatchesFiniteDifferences) {
  const Eigen::Matrix2Xd pos = some_robots();
  const std::vector<int> robots{0, 1, 2, 3, 4, 5};
  const double e = 1e-6;
  for (const Vec2& p : {Vec2(0.0, 0.0), Vec2(3.3, 0.2), Vec2(7.0, -2.0)}) {
    const Vec2 g = kernel_density(pos, robots, p, 1.5).grad;
    const double dx = (kernel_density(pos, robots, p + Vec2(e, 0), 1.5).rho - kernel_density(pos, robots, p - Vec2(e, 0), 1.5).rho) / (2 * e);
    const double dy = (kernel_density(pos, robots, p + Vec2(0, e), 1.5).rho - kernel_density(pos, robots, p - Vec2(0, e), 1.5).rho) / (2 * e);
    EXPECT_NEAR(g.x(), dx, 1e-9);
    EXPECT_NEAR(g.y(), dy, 1e-9);
  }
}

TEST(KernelDensity, AtTheRobotsEqualsThePointwiseSumOverTheRobotsInTheTube) {
  const Eigen::Matrix2Xd pos = some_robots();
  const std::vector<int> in_tube{0, 2, 3, 5};  // robots 1 and 4 have left
  std::vector<double> rho(6, -1.0);
  Eigen::Matrix2Xd grad = Eigen::Matrix2Xd::Zero(2, 6);
  std::vector<double> scratch;
  kernel_density_at_robots(pos, in_tube, 2.0, KernelNeighbours{}, 1, rho, grad, scratch);
  for (int i : in_tube) {
    const DensitySample s = kernel_density(pos, in_tube, pos.col(i), 2.0);
    EXPECT_NEAR(rho[i], s.rho, 1e-15);
    EXPECT_NEAR((grad.col(i) - s.grad).norm(), 0.0, 1e-15);
  }
  EXPECT_EQ(rho[1], -1.0);  // untouched
}

// A left bend whose width narrows: curvature and r_c' both matter.
Eigen::Matrix2Xd many_robots(int n) {
  Eigen::Matrix2Xd pos(2, n);
  for (int i = 0; i < n; ++i) pos.col(i) = Vec2(0.37 * i + std::sin(1.7 * i), 4.0 * std::cos(0.9 * i));
  return pos;
}

// Robots 0 .. n - 1, all in the tube.
std::vector<int> first_robots(int n) {
  std::vector<int> robots(n);
  std::iota(robots.begin(), robots.end(), 0);
  return robots;
}

TEST(KernelDensity, ThePairwiseAndThePerRobotSumsGiveTheSameBits) {
  const int n = 2100;  // above the parallel threshold
  const Eigen::Matrix2Xd pos = many_robots(n);
  const std::vector<int> robots = first_robots(n);
  std::vector<double> rho1(n), rho2(n);
  Eigen::Matrix2Xd g1(2, n), g2(2, n);
  std::vector<double> scratch;
  kernel_density_at_robots(pos, robots, 2.0, KernelNeighbours{}, 1, rho1, g1, scratch);  // pairwise
  kernel_density_at_robots(pos, robots, 2.0, KernelNeighbours{}, 2, rho2, g2, scratch);  // per robot, 2 threads
  EXPECT_EQ(rho1, rho2);
  EXPECT_TRUE((g1.array() == g2.array()).all());
}

TEST(KernelDensity, ThePairSumsWithACutoffGiveTheSameBitsOnOneAndTwoThreads) {
  const int n = 2100;
  const Eigen::Matrix2Xd pos = many_robots(n);
  const std::vector<int> robots = first_robots(n);
  NeighborGrid grid;
  grid.build(pos, robots, 0.5 * 8.0 * 2.0);
  std::vector<double> rho1(n), rho2(n), exact(n), scratch;
  Eigen::Matrix2Xd g1(2, n), g2(2, n), ge(2, n);
  kernel_density_at_robots(pos, robots, 2.0, KernelNeighbours{&grid, 16.0}, 1, rho1, g1, scratch);
  kernel_density_at_robots(pos, robots, 2.0, KernelNeighbours{&grid, 16.0}, 2, rho2, g2, scratch);
  EXPECT_EQ(rho1, rho2);
  EXPECT_TRUE((g1.array() == g2.array()).all());
  kernel_density_at_robots(pos, robots, 2.0, KernelNeighbours{}, 1, exact, ge, scratch);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(rho1[i], exact[i], 1e-13 * exact[i]);  // c = 8: 1.3e-14 left out
}

// What a cutoff of c bandwidths leaves out of rho_hat is at most exp(-c^2 / 2) of the kernel mass of the
// robots it leaves out, each of which weighs at most 1 / (2 pi N h^2) exp(-c^2 / 2).
TEST(KernelDensity, CutoffStaysWithinItsTruncationBound) {
  const int n = 700;
  const Eigen::Matrix2Xd pos = many_robots(n);
  const std::vector<int> robots = first_robots(n);
  std::vector<double> exact(n), cut(n);
  Eigen::Matrix2Xd ge(2, n), gc(2, n);
  std::vector<double> scratch;
  kernel_density_at_robots(pos, robots, 2.0, KernelNeighbours{}, 1, exact, ge, scratch);
  for (double c : {3.0, 4.0, 5.0}) {
    NeighborGrid grid;
    grid.build(pos, robots, 0.5 * c * 2.0);
    kernel_density_at_robots(pos, robots, 2.0, KernelNeighbours{&grid, c * 2.0}, 2, cut, gc, scratch);
    const double kernel_peak = 1.0 / (2.0 * M_PI * n * 4.0);
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
      EXPECT_LE(cut[i], exact[i] * (1.0 + 1e-14));  // it only leaves terms out (summed in another order)
      worst = std::max(worst, (exact[i] - cut[i]) / exact[i]);
      EXPECT_LE(exact[i] - cut[i], n * kernel_peak * std::exp(-c * c / 2) + 1e-18);
    }
    EXPECT_LT(worst, std::exp(-c * c / 2) * 20.0) << "c = " << c;  // relative, for this fairly even swarm
  }
}

// kde_method fast: the cutoff's pairs, four at a time, each kernel within kFastKernelError of std::exp's.
// rho_hat is then within that fraction (and the sums' rounding) of the cutoff's double sum, and each
// gradient component within it of sum_j K_j |x_i - x_j| (the norm's factors aside).
TEST(KernelDensity, FastStaysWithinItsKernelBoundOfTheCutoffSum) {
  const double h = 1.0;
  for (int n : {301, 2101}) {  // below and above the parallel threshold; odd, so runs end unpaired
    // Random swarms: uniform in a square of side 1.3 sqrt(n) (wide_10k's spacing), and a dense clump.
    for (double side : {1.3 * std::sqrt(n), 6.0}) {
      Eigen::Matrix2Xd pos(2, n);
      std::uint64_t state = 0x9e3779b97f4a7c15ull * n + static_cast<std::uint64_t>(side);
      auto uniform = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<double>(state >> 11) * 0x1.0p-53;
      };
      for (int i = 0; i < n; ++i) pos.col(i) = Vec2(200.0 + side * uniform(), -50.0 + side * uniform());
      const std::vector<int> robots = first_robots(n);
      for (double c : {2.0, 5.0, 8.0, 20.0}) {
        NeighborGrid grid;
        grid.build(pos, robots, 0.5 * c * h);
        KernelNeighbours cutoff{&grid, c * h}, fast = cutoff;
        fast.vectorised = true;
        std::vector<double> rho_d(n), rho_f(n), scratch;
        Eigen::Matrix2Xd g_d(2, n), g_f(2, n);
        kernel_density_at_robots(pos, robots, h, cutoff, 1, rho_d, g_d, scratch);
        kernel_density_at_robots(pos, robots, h, fast, 1, rho_f, g_f, scratch);
        const double norm = 1.0 / (2.0 * M_PI * n * h * h);
        const double bound = kFastKernelError + 4.0 * n * 0x1.0p-53;  // and the sums' rounding over <= n terms
        bool moved = false;
        for (int i = 0; i < n; ++i) {
          Vec2 scale = Vec2::Zero();
          grid.for_each_near_squared(pos.col(i), c * h, i, [&](int j, double d2) {
            scale += std::exp(-d2 / (2 * h * h)) * (pos.col(i) - pos.col(j)).cwiseAbs();
          });
          scale *= norm / (h * h);
          EXPECT_LE(std::abs(rho_f[i] - rho_d[i]), bound * rho_d[i]) << "n " << n << " c " << c << " robot " << i;
          EXPECT_LE(std::abs(g_f(0, i) - g_d(0, i)), bound * scale.x() + 1e-300);
          EXPECT_LE(std::abs(g_f(1, i) - g_d(1, i)), bound * scale.y() + 1e-300);
          moved = moved || rho_f[i] != rho_d[i];
        }
        EXPECT_TRUE(moved) << "the polynomial should move some sum's last bits: is the fast path taken?";
        // Bits do not depend on the threads, nor on whether the CPU has AVX2 (SSE2's instructions).
        KernelNeighbours portable = fast;
        portable.portable = true;
        for (const auto& [neighbours, threads] : {std::pair{fast, 2}, std::pair{portable, 1}}) {
          std::vector<double> rho_2(n);
          Eigen::Matrix2Xd g_2(2, n);
          kernel_density_at_robots(pos, robots, h, neighbours, threads, rho_2, g_2, scratch);
          EXPECT_EQ(rho_f, rho_2) << "threads " << threads << " portable " << neighbours.portable;
          EXPECT_TRUE((g_f.array() == g_2.array()).all());
        }
      }
    }
  }
}

// The kernel bound itself, measured: two robots at every distance from 0 to 37 bandwidths (the exponent from
// 0 to -700) give the kernel pair sum 1 + K; its relative error against std::exp stays within the bound.
TEST(KernelDensity, FastKernelsAreWithinTheirBoundOfExpAtEveryDistance) {
  const double h = 1.0;
  double worst = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const double d = 37.4 * k / 20000.0;
    Eigen::Matrix2Xd pos(2, 2);
    pos << 0.0, d, 0.0, 0.0;
    NeighborGrid grid;
    grid.build(pos, {0, 1}, 20.0);
    KernelNeighbours fast{&grid, 40.0 * h};
    fast.vectorised = true;
    std::vector<double> rho(2), scratch;
    Eigen::Matrix2Xd g(2, 2);
    kernel_density_at_robots(pos, {0, 1}, h, fast, 1, rho, g, scratch);
    const double kernel = rho[0] * (2.0 * M_PI * 2.0 * h * h) - 1.0;  // rho_hat = (1 + K) / (2 pi N h^2)
    const double exact = std::exp(-d * d / 2.0);
    // rho's own rounding, relative to 1 + K, bounds what can be seen of a kernel below 1.
    const double seen = std::abs(kernel - exact) - 8.0 * 0x1.0p-53 * (1.0 + exact);
    if (exact > 0.0) worst = std::max(worst, seen / exact);
    // The gradient carries the kernel alone: -K d / h^2 / (2 pi N h^2) at robot 0, towards robot 1.
    const double g_kernel = g(0, 0) * (2.0 * M_PI * 2.0 * h * h) * h * h;
    if (d > 0.0) EXPECT_LE(std::abs(g_kernel / d - exact), (kFastKernelError + 8.0 * 0x1.0p-53) * exact + 1e-300) << d;
  }
  EXPECT_LE(worst, kFastKernelError);
}

TEST(KernelDensity, FastKernelErrorIsThePolynomialsRemainderAndItsRounding) {
  const double r = std::log(2.0) / 2.0;  // |r| <= ln 2 / 2 after the reduction
  double remainder = std::pow(r, 11) * std::exp(r);
  for (int k = 2; k <= 11; ++k) remainder /= k;
  EXPECT_LT(remainder, 3.2e-13);
  EXPECT_LT(remainder + 64 * 0x1.0p-53, kFastKernelError);
}

Tube narrowing_bend(double upper_scale = 1.0) {
  return Tube(Curve({CurvePiece::arc({0, 0}, 12.0, -M_PI / 2, M_PI / 2)}, false),
              WidthProfile::piecewise({2.0, 16.0}, {3.0 * upper_scale, 1.2 * upper_scale}),
              WidthProfile::piecewise({2.0, 16.0}, {3.0, 1.2}));
}

// The model's normaliser A = integral of 2 r_c^2 dl takes the area of C(l) per dl as 2 r_c (the paper's
// Definition of area). The true area element integrates (1 - kappa lambda) over the cross-section, which
// gives 2 r_c exactly when r_u = r_d or kappa = 0: then rho_d integrates to 1 over R_O.
TEST(DesiredDensity, IntegratesToOneOverTheOccupiedRegionOfASymmetricBend) {
  const Tube t = narrowing_bend();
  const OccupiedRegion r = occupied_region(t, {3.0, 7.5, 14.0});
  EXPECT_DOUBLE_EQ(r.l_b, 3.0);
  EXPECT_DOUBLE_EQ(r.l_f, 14.0);
  // Midpoint rule in <l, lambda> with the area element (1 - kappa lambda).
  const int n = 2000, m = 200;
  double total = 0.0;
  for (int a = 0; a < n; ++a) {
    const double l = r.l_b + (r.l_f - r.l_b) * (a + 0.5) / n;
    const CurveFrame f = t.frame(l);
    const double ru = t.r_u(l).value, rd = t.r_d(l).value;
    for (int b = 0; b < m; ++b) {
      const double lambda = -rd + (ru + rd) * (b + 0.5) / m;
      const double dA = (r.l_f - r.l_b) / n * (ru + rd) / m * (1.0 - f.curvature * lambda);
      total += desired_density(t, r, {l, lambda}, f).rho * dA;
    }
  }
  EXPECT_NEAR(total, 1.0, 1e-6);
  EXPECT_EQ(desired_density(t, r, {2.0, 0.0}, t.frame(2.0)).rho, 0.0);  // outside R_O
}

TEST(DesiredDensity, OfAnAsymmetricBendMissesOneByTheCurvatureTermOfTheAreaElement) {
  const Tube t = narrowing_bend(1.2);
  const OccupiedRegion r = occupied_region(t, {3.0, 14.0});
  // Exact integral: rho_d = r_c / A is constant across C(l), and C(l) has area
  // (r_u + r_d) - kappa (r_u^2 - r_d^2) / 2 per dl.
  double total = 0.0;
  const int n = 20000;
  for (int a = 0; a < n; ++a) {
    const double l = r.l_b + (r.l_f - r.l_b) * (a + 0.5) / n;
    const double ru = t.r_u(l).value, rd = t.r_d(l).value, kappa = t.frame(l).curvature;
    total += desired_density(t, r, {l, 0.0}, t.frame(l)).rho * ((ru + rd) - kappa * (ru * ru - rd * rd) / 2) *
             (r.l_f - r.l_b) / n;
  }
  EXPECT_LT(total, 1.0 - 1e-3);  // the upper (inner) side is wider: less area than 2 r_c dl
  EXPECT_GT(total, 0.95);
}

TEST(DesiredDensity, GradientMatchesFiniteDifferences) {
  const Tube t = narrowing_bend();
  const OccupiedRegion r = occupied_region(t, {3.0, 14.0});
  const double e = 1e-6;
  for (const Vec2& p : {Vec2(5.0, -10.0), Vec2(8.0, -8.5), Vec2(9.5, -6.0)}) {
    auto rho = [&](const Vec2& x) {
      const Curvilinear q = t.project(x);
      return desired_density(t, r, q, t.frame(q.l)).rho;
    };
    const Curvilinear q = t.project(p);
    ASSERT_TRUE(r.contains(t, q.l));
    const Vec2 g = desired_density(t, r, q, t.frame(q.l)).grad;
    EXPECT_NEAR(g.x(), (rho(p + Vec2(e, 0)) - rho(p - Vec2(e, 0))) / (2 * e), 1e-8);
    EXPECT_NEAR(g.y(), (rho(p + Vec2(0, e)) - rho(p - Vec2(0, e))) / (2 * e), 1e-8);
  }
}

TEST(OccupiedRegion, OnALoopIsTheShortestArcHoldingEveryRobot) {
  const Tube loop(Curve({CurvePiece::arc({0, 0}, 10.0, 0.0, 2.0 * M_PI)}, true), WidthProfile::constant(2.0),
                  WidthProfile::constant(2.0));
  const double L = loop.length();
  const OccupiedRegion r = occupied_region(loop, {1.0, 2.0, L - 1.0});
  EXPECT_NEAR(r.l_b, L - 1.0, 1e-12);
  EXPECT_NEAR(r.l_f, L + 2.0, 1e-12);
  EXPECT_NEAR(r.A, 8.0 * 3.0, 1e-9);
  EXPECT_TRUE(r.contains(loop, 0.5));
  EXPECT_FALSE(r.contains(loop, 10.0));
}

TEST(DensityError, MatchesAFineRiemannSum) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {20, 0})}, false), WidthProfile::constant(3.0),
               WidthProfile::constant(3.0));
  const Eigen::Matrix2Xd pos = some_robots();
  const std::vector<int> robots{0, 1, 2, 3, 4, 5};
  const OccupiedRegion r = occupied_region(t, {1.0, 2.5, 3.1, 4.0, 6.2, 7.7});
  double sum = 0.0;
  const int n = 700, m = 600;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < m; ++b) {
      const double x = r.l_b + (r.l_f - r.l_b) * (a + 0.5) / n, y = -3.0 + 6.0 * (b + 0.5) / m;
      const double e = kernel_density(pos, robots, Vec2(x, y), 2.0).rho - 3.0 / r.A;
      sum += e * e * (r.l_f - r.l_b) / n * 6.0 / m;
    }
  NeighborGrid grid;
  grid.build(pos, robots, 0.5 * kErrorCutoff * 2.0);
  std::vector<double> scratch;
  EXPECT_NEAR(density_l2_error(t, r, robots, 2.0, grid, 1, scratch), std::sqrt(sum), 1e-5 * std::sqrt(sum));
}

}  // namespace
}  // namespace tubeswarm
