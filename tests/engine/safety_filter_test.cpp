// The safety filter (src/engine/safety_filter.cpp and the filter_commands stage): the QP's answers, the discrete
// barrier conditions it promises, its identity where nothing binds, and the rule for infeasible cases.
#include "engine/safety_filter.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

const ReachDisc kDisc{Vec2::Zero(), 3.0};

TEST(NearestSafeVelocity, IsTheCommandItselfBitForBitWhenItMeetsEveryCondition) {
  const Vec2 u(0.1 + 1e-17, -0.3 / 7.0);
  const HalfPlane planes[] = {{Vec2(1, 0), -1.0}, {Vec2(0, 1), -2.0}, {Vec2(-0.6, 0.8), -0.5}};
  const FilteredCommand f = nearest_safe_velocity(u, kDisc, planes);
  EXPECT_FALSE(f.changed);
  EXPECT_TRUE(f.feasible);
  EXPECT_EQ(f.velocity.x(), u.x());
  EXPECT_EQ(f.velocity.y(), u.y());
}

TEST(NearestSafeVelocity, ProjectsOntoOneLineAndOntoTheCornerOfTwo) {
  // x >= 1: the nearest point of (0, 0.5) is (1, 0.5).
  const HalfPlane one[] = {{Vec2(1, 0), 1.0}};
  FilteredCommand f = nearest_safe_velocity(Vec2(0, 0.5), kDisc, one);
  EXPECT_TRUE(f.changed);
  EXPECT_NEAR(f.velocity.x(), 1.0, 1e-15);
  EXPECT_NEAR(f.velocity.y(), 0.5, 1e-15);
  // x >= 1 and y >= 1: the corner (1, 1), whichever comes first.
  const HalfPlane two[] = {{Vec2(1, 0), 1.0}, {Vec2(0, 1), 1.0}};
  const HalfPlane swapped[] = {two[1], two[0]};
  for (auto planes : {std::span<const HalfPlane>(two), std::span<const HalfPlane>(swapped)}) {
    f = nearest_safe_velocity(Vec2(0, 0), kDisc, planes);
    EXPECT_NEAR(f.velocity.x(), 1.0, 1e-15);
    EXPECT_NEAR(f.velocity.y(), 1.0, 1e-15);
  }
  // Outside the reach disc: onto its rim, which is the robot model's own limit, not the filter's change.
  f = nearest_safe_velocity(Vec2(6, 0), kDisc, {});
  EXPECT_FALSE(f.changed);
  EXPECT_NEAR(f.velocity.x(), 3.0, 1e-15);
}

TEST(NearestSafeVelocity, MatchesABruteForceSearchOfTheFeasibleSet) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<HalfPlane> planes;
    for (int k = 0; k < 1 + trial % 5; ++k) {
      const double a = 3.14159265358979 * unit(rng);
      planes.push_back({Vec2(std::cos(a), std::sin(a)), 1.5 * unit(rng)});
    }
    const Vec2 u(3 * unit(rng), 3 * unit(rng));
    const FilteredCommand f = nearest_safe_velocity(u, kDisc, planes);
    // Brute force: the optimum is u, or u projected onto a line or onto the disc's rim, or where two lines,
    // or a line and the rim, meet. The nearest feasible candidate is the answer.
    std::vector<Vec2> candidates = {u, u.norm() > 3.0 ? Vec2(3.0 * u / u.norm()) : u};
    for (size_t a = 0; a < planes.size(); ++a) {
      const HalfPlane& p = planes[a];
      candidates.push_back(u + (p.bound - p.normal.dot(u)) * p.normal);
      const Vec2 base = p.bound * p.normal, dir(-p.normal.y(), p.normal.x());
      const double q = 9.0 - base.squaredNorm();
      if (q >= 0) {
        candidates.push_back(base + std::sqrt(q) * dir);
        candidates.push_back(base - std::sqrt(q) * dir);
      }
      for (size_t b = a + 1; b < planes.size(); ++b) {
        const HalfPlane& r = planes[b];
        const double det = p.normal.x() * r.normal.y() - p.normal.y() * r.normal.x();
        if (std::abs(det) < 1e-12) continue;
        candidates.push_back(Vec2((p.bound * r.normal.y() - r.bound * p.normal.y()) / det,
                                  (p.normal.x() * r.bound - r.normal.x() * p.bound) / det));
      }
    }
    double best = INFINITY;
    for (const Vec2& v : candidates) {
      bool ok = v.norm() <= 3.0 + 1e-9;
      for (const HalfPlane& h : planes) ok = ok && h.normal.dot(v) >= h.bound - 1e-9;
      if (ok) best = std::min(best, (v - u).norm());
    }
    if (!f.feasible) {
      EXPECT_EQ(best, INFINITY) << "trial " << trial << ": a feasible point exists";
      continue;
    }
    for (const HalfPlane& h : planes) EXPECT_GE(h.normal.dot(f.velocity), h.bound - 1e-9) << "trial " << trial;
    EXPECT_LE(f.velocity.norm(), 3.0 + 1e-12);
    EXPECT_NEAR((f.velocity - u).norm(), best, 1e-9) << "trial " << trial;
  }
}

TEST(NearestSafeVelocity, WithNoFeasiblePointRelaxesEveryBoundByTheLeastCommonAmount) {
  // x >= 1 and x <= -1 cannot both hold: relaxed by 1 each, x = 0 meets both.
  const HalfPlane planes[] = {{Vec2(1, 0), 1.0}, {Vec2(-1, 0), 1.0}};
  const FilteredCommand f = nearest_safe_velocity(Vec2(2, 0.5), kDisc, planes);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(f.changed);
  EXPECT_NEAR(f.relaxation, 1.0, 1e-12);
  EXPECT_NEAR(f.velocity.x(), 0.0, 1e-9);
  EXPECT_NEAR(f.velocity.y(), 0.5, 1e-9);
  EXPECT_TRUE(f.velocity.allFinite());
  // Beyond the reach disc: x >= 5 with |v| <= 3 is capped at what the disc gives along x, the rim, marked
  // infeasible, and leaves a wall condition beside it whole (y >= -0.5 still holds exactly).
  const HalfPlane far[] = {{Vec2(1, 0), 5.0}, {Vec2(0, 1), -0.5}};
  const FilteredCommand g = nearest_safe_velocity(Vec2(0, -2), kDisc, far);
  EXPECT_FALSE(g.feasible);
  EXPECT_TRUE(g.changed);
  EXPECT_EQ(g.relaxation, 0.0);
  EXPECT_NEAR(g.velocity.x(), 3.0, 1e-9);
  EXPECT_GE(g.velocity.y(), -0.5 - 1e-12);
}

TEST(PairShare, SplitsSideBySideEvenlyAndLeavesTheRobotAheadTheSmallShare) {
  EXPECT_DOUBLE_EQ(pair_share(0.0, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(pair_share(1.0, 0.5), kShareAhead);
  EXPECT_DOUBLE_EQ(pair_share(-1.0, 0.5), 1.0 - kShareAhead);
  EXPECT_DOUBLE_EQ(pair_share(0.3, 0.5) + pair_share(-0.3, 0.5), 1.0);  // the pair's shares add up
}

// A crowded straight tube: robots packed close to each other and to the walls, random commands.
std::string crowded_scene(std::uint64_t seed, const std::string& extra = "") {
  return test::straight_tube_yaml(20, 2.0,
                                  "    - random: {count: 18, from: 1, to: 9}\n"
                                  "simulation: {seed: " + std::to_string(seed) + "}\n" + extra);
}

// The discrete barrier conditions after the step p + v dt, exactly (not linearised).
void expect_barrier_conditions_hold(const Scene& scene, const State& before, const Eigen::Matrix2Xd& next) {
  const double rs = scene.robots.safety_radius, dt = scene.simulation.dt, gamma = scene.safety.gamma(dt);
  const double slack = 1e-12;
  for (int i : before.active) {
    for (int j : before.active) {
      if (j <= i) continue;
      const double h0 = (before.pos.col(i) - before.pos.col(j)).norm() - 2 * rs - kFilterClearance;
      const double h1 = (next.col(i) - next.col(j)).norm() - 2 * rs - kFilterClearance;
      EXPECT_GE(h1, (1 - gamma) * h0 - slack) << "robots " << i << ", " << j;
    }
    const double w0 = scene.walls.distance(before.pos.col(i)) - rs - kFilterClearance;
    const double w1 = scene.walls.distance(next.col(i)) - rs - kFilterClearance;
    EXPECT_GE(w1, (1 - gamma) * w0 - slack) << "robot " << i;
  }
}

TEST(FilterCommands, AFilteredCommandNeverBreaksTheDiscreteBarrierConditionOverRandomConfigurations) {
  long filtered = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Scene scene = test::scene_from(crowded_scene(seed));
    State s = initial_state(scene);
    project_robots(scene, s);
    estimate_density(scene, s);
    compute_control(scene, s);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i : s.active) {  // hostile commands: anywhere in the speed limit's disc
      Vec2 u(unit(rng), unit(rng));
      s.vel.col(i) = scene.controller.v_max * u / std::max(1.0, u.norm());
    }
    const Eigen::Matrix2Xd pos = s.pos;
    filter_commands(scene, s);
    const Eigen::Matrix2Xd next = pos + scene.simulation.dt * s.vel;
    State before;
    before.pos = pos;
    before.active = s.active;
    expect_barrier_conditions_hold(scene, before, next);
    for (int i : s.active) {
      EXPECT_LE(s.vel.col(i).norm(), scene.controller.v_max * (1 + 1e-12));
      filtered += s.filtered[i];
    }
    EXPECT_EQ(s.filter_totals.infeasible, 0) << "seed " << seed;
  }
  EXPECT_GT(filtered, 100);  // the conditions were at work, not idle
}

TEST(FilterCommands, IsTheIdentityBitForBitWhereNoConditionBinds) {
  // Robots 4 m apart in a 10 m wide tube: no neighbour or wall within reach of a condition, so the runs
  // with and without the filter are the same to the bit.
  const std::string placement = "    - positions: [[2, 0], [6, 0], [10, 0], [2, 4], [2, -4]]\n";
  const std::string yaml = test::straight_tube_yaml(40, 5.0, placement + "simulation: {duration: 5}\n");
  const Scene with = test::scene_from(yaml);
  const Scene without = test::scene_from(yaml + "safety: {filter: none}\n");
  State a = initial_state(with), b = initial_state(without);
  for (int k = 0; k < 300; ++k) {
    step(with, a);
    step(without, b);
  }
  EXPECT_EQ(a.filter_totals.robot_steps, 0);
  for (int i = 0; i < with.robot_count(); ++i) {
    EXPECT_EQ(a.pos(0, i), b.pos(0, i));
    EXPECT_EQ(a.pos(1, i), b.pos(1, i));
    EXPECT_EQ(a.vel(0, i), b.vel(0, i));
  }
}

TEST(FilterCommands, RobotsInsideEachOthersEnvelopeGetTheRelaxationRuleCountedAndNoNaN) {
  // Two robots 0.9 m apart (inside 2 r_s) squeezed between walls 2 r_s + 0.1 m apart: they may not close
  // in, and the walls leave them no room to part. Built by hand: the loader refuses overlaps at t = 0.
  const Scene scene = test::scene_from(test::straight_tube_yaml(20, 0.55, "    - positions: [[2, 0], [4, 0]]\n"));
  State s = initial_state(scene);
  s.pos.col(0) = Vec2(2.0, -0.45);
  s.pos.col(1) = Vec2(2.0, 0.45);
  s.projected_step = -1;
  project_robots(scene, s);
  estimate_density(scene, s);
  compute_control(scene, s);
  filter_commands(scene, s);
  EXPECT_GT(s.filter_totals.infeasible, 0);
  EXPECT_GT(s.filter_totals.max_relaxation, 0.0);
  EXPECT_TRUE(s.vel.allFinite());
  // The run goes on, counts it, and never writes a NaN.
  for (int k = 0; k < 50; ++k) step(scene, s);
  EXPECT_FALSE(s.fault.raised) << s.fault.what;
}

}  // namespace
}  // namespace tubeswarm
