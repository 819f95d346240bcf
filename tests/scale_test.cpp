// The fast paths (KDE cutoff, neighbour grids, threads) against the exact methods.
#include <cmath>

#include <gtest/gtest.h>

#include "metrics.hpp"
#include "metrics_rows.hpp"
#include "safety.hpp"
#include "run.hpp"
#include "simulation.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

// A few hundred robots that pass a narrow section, so that some leave within the run.
std::string few_hundred(const std::string& extra) {
  return "tube:\n  curve:\n    - line: {from: [0, 0], to: [60, 0]}\n"
         "  radius: {piecewise: [{at: 30, r: 8}, {at: 45, r: 0.9}, {at: 60, r: 8}]}\n"
         "robots:\n  placement:\n    - grid: {origin: [1.5, -7], rows: 11, columns: 22, spacing: 1.3}\n"
         "controller:\n  h: 1.5\n" + extra + "simulation: {duration: 20}\noutput: {every: 50}\n";
}

State run_scene(const std::string& yaml) {
  const Scene scene = test::scene_from(yaml);
  State s = initial_state(scene);
  run(scene, s);
  return s;
}

// At the default cutoff of 8 bandwidths what is left out, exp(-32) = 1.3e-14 of the kernel mass, is below the
// rounding of the sums: the run matches the exact sum's, exits and all.
TEST(FastPaths, TheDefaultKdeCutoffGivesTheExactSumsExitsAndMetrics) {
  const State exact = run_scene(few_hundred("  kde_cutoff: exact\n"));
  const State cut = run_scene(few_hundred(""));
  ASSERT_GT(exact.exited(), 10);
  EXPECT_EQ(cut.exited(), exact.exited());
  for (size_t i = 0; i < exact.exit_time.size(); ++i)
    EXPECT_EQ(std::isnan(cut.exit_time[i]) ? -1.0 : cut.exit_time[i],
              std::isnan(exact.exit_time[i]) ? -1.0 : exact.exit_time[i]) << "robot " << i;
  ASSERT_EQ(cut.rows.size(), exact.rows.size());
  for (size_t k = 0; k < exact.rows.size(); ++k) {
    EXPECT_NEAR(cut.rows[k].amd, exact.rows[k].amd, 1e-9 * exact.rows[k].amd) << "t = " << exact.rows[k].t;
    EXPECT_NEAR(cut.rows[k].density_l2_error, exact.rows[k].density_l2_error, 1e-9 * exact.rows[k].density_l2_error);
  }
  EXPECT_NEAR(cut.min_robot_distance, exact.min_robot_distance, 1e-9);
}

// A shorter cutoff is a speed-for-exactness trade that a scene may make: at 5 bandwidths (3.7e-6 of the
// mass left out) the robots still keep apart, but who passes a single-file section first changes.
TEST(FastPaths, AShortCutoffStaysSafeThoughTrajectoriesDrift) {
  const State exact = run_scene(few_hundred("  kde_cutoff: exact\n"));
  const State cut = run_scene(few_hundred("  kde_cutoff: 5\n"));
  EXPECT_NEAR(cut.rows[1].amd, exact.rows[1].amd, 1e-3 * exact.rows[1].amd);  // t = 0.5 s: still close
  EXPECT_GT(cut.min_robot_distance, 1.0);
  EXPECT_EQ(cut.contacts_robot_robot, 0);
}

TEST(FastPaths, GridMetricsEqualBruteForceOverAllPairsAndAllWallSegments) {
  const Scene scene = test::scene_from(few_hundred("  kde_cutoff: 5\n"));
  State s = initial_state(scene);
  run(scene, s, {}, 400);  // t = 4 s, a row
  ASSERT_EQ(s.rows.back().t, s.time);
  double sum = 0.0, min_pair = INFINITY, min_wall = INFINITY;
  auto segment = [](const Vec2& p, const Vec2& a, const Vec2& b) {
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    return (p - a - t * (b - a)).norm();
  };
  for (int i : s.active) {
    double nearest = INFINITY;
    for (int j : s.active)
      if (j != i) nearest = std::min(nearest, (s.pos.col(i) - s.pos.col(j)).norm());
    sum += nearest;
    min_pair = std::min(min_pair, nearest);
    for (const auto* wall : {&scene.walls.upper(), &scene.walls.lower()})
      for (size_t k = 0; k + 1 < wall->size(); ++k)
        min_wall = std::min(min_wall, segment(s.pos.col(i), (*wall)[k], (*wall)[k + 1]));
  }
  EXPECT_NEAR(s.rows.back().amd, sum / s.active.size(), 1e-12);
  EXPECT_DOUBLE_EQ(s.rows.back().min_robot_distance, min_pair);
  EXPECT_NEAR(s.rows.back().min_wall_distance, min_wall, 1e-12);
}

TEST(FastPaths, ResultsDoNotDependOnTheThreadCount) {
  // 2500 robots: the per-robot stages do run on two threads.
  const std::string yaml =
      "tube:\n  curve:\n    - line: {from: [0, 0], to: [200, 0]}\n  radius: 40\n"
      "robots:\n  placement:\n    - grid: {origin: [2, -32], rows: 50, columns: 50, spacing: 1.3}\n"
      "controller: {h: 1}\nsimulation: {duration: 0.5, threads: THREADS}\n";
  auto with = [&](int t) {
    std::string y = yaml;
    y.replace(y.find("THREADS"), 7, std::to_string(t));
    return run_scene(y);
  };
  const State one = with(1), two = with(2);
  EXPECT_EQ(two.threads, 2);
  EXPECT_TRUE((one.pos.array() == two.pos.array()).all());
  EXPECT_TRUE((one.vel.array() == two.vel.array()).all());
  EXPECT_EQ(metrics_csv(one.rows), metrics_csv(two.rows));
}

// run() computes each step's distances and safety watch during the next step's Box2D step, on a second
// thread: the same rows, minima and events as step() computing them in place, its rows recorded after it.
TEST(FastPaths, MetricsBesideBox2DEqualMetricsInPlace) {
  const Scene scene = test::scene_from(
      "tube:\n  curve:\n    - line: {from: [0, 0], to: [120, 0]}\n"
      "  radius: {piecewise: [{at: 0, r: 40}, {at: 70, r: 40}, {at: 90, r: 20}]}\n"
      "robots:\n  placement:\n    - grid: {origin: [2, -32], rows: 50, columns: 50, spacing: 1.3}\n"
      "controller: {h: 1}\nsimulation: {duration: 1, threads: 2}\noutput: {every: 5}\n");
  State in_place = initial_state(scene), beside = initial_state(scene);
  MetricsRows::record(scene, in_place);  // t = 0
  while (in_place.step < scene.total_steps()) {
    step(scene, in_place);
    MetricsRows::record(scene, in_place);
  }
  EXPECT_EQ(run(scene, beside), RunOutcome::Completed);
  EXPECT_FALSE(beside.observation_pending);
  EXPECT_EQ(metrics_csv(in_place.rows), metrics_csv(beside.rows));
  EXPECT_EQ(in_place.rows.size(), 21u);
  EXPECT_EQ(in_place.min_robot_distance, beside.min_robot_distance);
  EXPECT_EQ(in_place.min_wall_distance, beside.min_wall_distance);
  EXPECT_EQ(violations_csv_rows(in_place.envelope.events()), violations_csv_rows(beside.envelope.events()));
  EXPECT_EQ(in_place.envelope.closed_count(), beside.envelope.closed_count());
  EXPECT_EQ(in_place.stage_seconds.metrics > 0.0, beside.stage_seconds.metrics > 0.0);
}

}  // namespace
}  // namespace tubeswarm
