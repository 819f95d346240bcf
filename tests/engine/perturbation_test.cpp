// Perturbations: seeded, deterministic, and nothing at all when off.
#include "engine/perturbation.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/metrics.hpp"
#include "engine/simulation.hpp"
#include "load/scene_error.hpp"
#include "load/scene_loader.hpp"
#include "observers.hpp"
#include "run/csv_tables.hpp"
#include "run/run.hpp"
#include "scripted.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

// A run's last state, and its metrics.csv as the run would write it.
struct PerturbedRun {
  State state;
  std::string metrics;
};

PerturbedRun run_perturbed_paper(const std::vector<std::string>& overrides) {
  const Scene s = load_scene(test::source_path("scenes/paper_narrow.yaml"), set_overrides(overrides));
  PerturbedRun r{initial_state(s), {}};
  test::RowLog log;
  EXPECT_EQ(run(s, r.state, {&log}), RunOutcome::Completed);
  r.metrics = metrics_csv(log.rows);
  return r;
}

TEST(Perturbations, AtZeroTheRunIsTodaysBitForBit) {
  const PerturbedRun plain = run_perturbed_paper({"simulation.duration=10"});
  const PerturbedRun zero = run_perturbed_paper({"simulation.duration=10", "robots.latency_steps=0", "robots.dropout=0",
                              "robots.noise={velocity: 0, position: 0}"});
  EXPECT_TRUE((plain.state.pos.array() == zero.state.pos.array()).all());
  EXPECT_EQ(plain.metrics, zero.metrics);
}

TEST(Perturbations, TheSameSeedGivesTheSameRunAndAnotherSeedAnother) {
  const std::vector<std::string> noisy = {"simulation.duration=10", "robots.noise={velocity: 0.05, position: 0.02}",
                                          "robots.latency_steps=3", "robots.dropout=0.1"};
  const PerturbedRun a = run_perturbed_paper(noisy), b = run_perturbed_paper(noisy);
  std::vector<std::string> other = noisy;
  other.push_back("simulation.seed=2");
  const PerturbedRun c = run_perturbed_paper(other), plain = run_perturbed_paper({"simulation.duration=10"});
  EXPECT_TRUE((a.state.pos.array() == b.state.pos.array()).all());
  EXPECT_EQ(a.metrics, b.metrics);
  EXPECT_FALSE((a.state.pos.array() == c.state.pos.array()).all());
  EXPECT_FALSE((a.state.pos.array() == plain.state.pos.array()).all());
}

// The guarantee assumes the controller sees where the robots are. Noise and lost commands of this size
// leave it intact on the paper's scenario; 30 ms of latency at up to 3 m/s does not, and Box2D, the
// independent judge, sees the bodies touch (docs/safety.md, perturbations).
TEST(Perturbations, TheFilterKeepsThePapersRunSafeUnderEachAndWithoutItLatencyBreaksTheGuarantee) {
  // The filter keeps how far a seen position may be off (v_max dt a step of latency, 4 sigma of noise a
  // component) on top of the clearance; without it, 30 ms of latency lets the bodies touch, which Box2D sees.
  for (const char* perturbation : {"robots.noise={velocity: 0.05}", "robots.noise={position: 0.02}",
                                   "robots.dropout=0.1", "robots.latency_steps=3"}) {
    const State st = run_perturbed_paper({perturbation}).state;
    EXPECT_EQ(st.contacts_robot_robot + st.contacts_robot_wall, 0) << perturbation;
    EXPECT_GT(st.min_robot_distance, 1.0) << perturbation;
    EXPECT_GE(st.exited(), 2) << perturbation;  // it still moves the swarm through (latency: 2, queued)
  }
  const State late = run_perturbed_paper({"robots.latency_steps=3", "safety.filter=none"}).state;
  EXPECT_GT(late.contacts_robot_robot, 0);
  EXPECT_LT(late.min_robot_distance, 1.0);
}

TEST(Perturbations, TheControllerSeesThePositionsOfLatencyStepsAgo) {
  RobotParams r;
  r.latency_steps = 2;
  Perturbation p;
  Eigen::Matrix2Xd pos = Eigen::Matrix2Xd::Zero(2, 1);
  p.start(r, 1, pos, {Curvilinear{}}, {CurveFrame{}});
  const std::vector<int> active = {0};
  for (int step = 0; step < 6; ++step) {
    pos(0, 0) = step;
    p.sense(r, pos, active);
    EXPECT_EQ(p.seen(0, 0), std::max(0, step - 2)) << "step " << step;
  }
}

TEST(Perturbations, GaussianDrawsHaveMeanZeroAndUnitVarianceAndChanceItsProbability) {
  Perturbation p;
  p.start(RobotParams{}, 7, Eigen::Matrix2Xd::Zero(2, 0), {}, {});
  double sum = 0.0, squares = 0.0;
  int hits = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const Vec2 g = p.gaussian();
    sum += g.x() + g.y();
    squares += g.squaredNorm();
    hits += p.chance(0.3);
  }
  EXPECT_NEAR(sum / (2 * n), 0.0, 0.01);
  EXPECT_NEAR(squares / (2 * n), 1.0, 0.02);
  EXPECT_NEAR(static_cast<double>(hits) / n, 0.3, 0.01);
}

// One robot on a long straight tube driven by a script, with `robots_extra` in its robots block.
Scene lone_robot(const std::string& robots_extra) {
  std::string y = test::straight_tube_yaml(200, 3, "    - positions: [[2, 0]]\n");
  y.replace(y.find("robots:\n"), 8, "robots:\n" + robots_extra);
  return test::scene_from(y);
}

// A lost command repeats the one the robot executed the step before (zero before its first), with the
// dropout's probability: over 4000 steps, within 4.5 binomial standard deviations of 0.3 x 4000.
TEST(Perturbations, ADroppedCommandRepeatsTheLastExecutedOneAtTheDropoutsRate) {
  const Scene scene = lone_robot("  dropout: 0.3\n");
  State s = initial_state(scene);
  Vec2 executed = Vec2::Zero();
  const int steps = 4000;
  int kept = 0;
  for (int k = 0; k < steps; ++k) {
    const Vec2 command(0.5 + 0.001 * (k % 97), 0.0);  // a different command every step
    test::scripted_step(scene, s, [&](State& st) { st.vel.col(0) = command; });
    const Vec2 now = s.vel.col(0);
    if (now != command) {
      ++kept;
      EXPECT_EQ(now, executed) << "step " << k << ": a lost command is the last executed one";
    }
    EXPECT_EQ(Vec2(s.body_velocity.col(0)), now) << "step " << k << ": the body moves at what it executes";
    executed = now;
  }
  const double sd = std::sqrt(steps * 0.3 * 0.7);
  EXPECT_NEAR(kept, 0.3 * steps, 4.5 * sd);
}

// Velocity noise is what the body executes minus the command, N(0, sigma^2) on each component; position noise
// is what the controller sees minus where the robot is. Their measured spread, over 8000 draws each, within
// 10 % of sigma (the sample standard deviation's own spread is 0.8 % here).
TEST(Perturbations, TheNoisesMeasuredSpreadIsItsSigma) {
  const double sigma_v = 0.05, sigma_p = 0.02;
  const Scene scene = lone_robot("  noise: {velocity: 0.05, position: 0.02}\n");
  State s = initial_state(scene);
  double sum_v = 0, squares_v = 0, sum_p = 0, squares_p = 0;
  const int steps = 4000;
  for (int k = 0; k < steps; ++k) {
    test::scripted_step(scene, s, [&](State& st) { st.vel.col(0) = Vec2(0.5, 0.0); });
    const Vec2 dv = Vec2(s.body_velocity.col(0)) - Vec2(0.5, 0.0);
    sum_v += dv.x() + dv.y();
    squares_v += dv.squaredNorm();
    s.perturbation.sense(scene.robots, s.pos, s.active);
    const Vec2 dp = Vec2(s.perturbation.seen.col(0)) - Vec2(s.pos.col(0));
    sum_p += dp.x() + dp.y();
    squares_p += dp.squaredNorm();
  }
  const double n = 2.0 * steps;
  EXPECT_NEAR(sum_v / n, 0.0, 5.0 * sigma_v / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(squares_v / n), sigma_v, 0.1 * sigma_v);
  EXPECT_NEAR(sum_p / n, 0.0, 5.0 * sigma_p / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(squares_p / n), sigma_p, 0.1 * sigma_p);
}

std::string override_refusal(const std::string& field) {
  std::string y = test::straight_tube_yaml(10, 2, "    - positions: [[2, 0]]\n");
  y.replace(y.find("robots:\n"), 8, "robots:\n" + field);
  return test::scene_refusal(y);
}

TEST(Perturbations, OutOfRangeValuesAreRefusedWhereTheyAreWritten) {
  EXPECT_EQ(override_refusal("  dropout: 0.5\n  latency_steps: 10\n  noise: {velocity: 0.1, position: 0.1}\n"), "");
  EXPECT_NE(override_refusal("  dropout: 1\n").find("expected a probability below 1"), std::string::npos);
  EXPECT_NE(override_refusal("  noise: {velocity: -1}\n").find("velocity"), std::string::npos);
  EXPECT_NE(override_refusal("  noise: {speed: 1}\n").find("unknown field 'speed'"), std::string::npos);
  EXPECT_NE(override_refusal("  latency_steps: 2.5\n").find("latency_steps"), std::string::npos);
  EXPECT_NE(override_refusal("  latency_steps: 100000\n").find("latency_steps"), std::string::npos);
}

}  // namespace
}  // namespace tubeswarm
