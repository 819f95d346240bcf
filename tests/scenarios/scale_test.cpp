// The fast paths (KDE cutoff, neighbour grids, threads) against the exact methods.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/metrics.hpp"
#include "engine/safety.hpp"
#include "engine/simulation.hpp"
#include "observers.hpp"
#include "run/csv_tables.hpp"
#include "run/metrics_rows.hpp"
#include "run/run.hpp"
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

// A run's last state and the metrics rows it recorded.
struct ScaledRun {
  State state;
  std::vector<MetricsRow> rows;
};

ScaledRun run_scaled_scene(const std::string& yaml) {
  const Scene scene = test::scene_from(yaml);
  ScaledRun r{initial_state(scene), {}};
  test::RowLog log;
  run(scene, r.state, {&log});
  r.rows = std::move(log.rows);
  return r;
}

// At the default cutoff of 8 bandwidths what is left out, exp(-32) = 1.3e-14 of the kernel mass, is below the
// rounding of the sums: the cutoff's std::exp sums give the exact sum's run, exits and all. (fast, the default
// method, moves each kernel by up to 4e-13 more: it is judged by ensembles, docs/performance.md.)
TEST(FastPaths, TheDefaultKdeCutoffGivesTheExactSumsExitsAndMetrics) {
  const ScaledRun exact_run = run_scaled_scene(few_hundred("  kde_cutoff: exact\n"));
  const ScaledRun cut_run = run_scaled_scene(few_hundred("  kde_method: cutoff\n"));
  const State &exact = exact_run.state, &cut = cut_run.state;
  ASSERT_GT(exact.exited(), 10);
  EXPECT_EQ(cut.exited(), exact.exited());
  for (size_t i = 0; i < exact.exit_time.size(); ++i)
    EXPECT_EQ(std::isnan(cut.exit_time[i]) ? -1.0 : cut.exit_time[i],
              std::isnan(exact.exit_time[i]) ? -1.0 : exact.exit_time[i]) << "robot " << i;
  ASSERT_EQ(cut_run.rows.size(), exact_run.rows.size());
  for (size_t k = 0; k < exact_run.rows.size(); ++k) {
    EXPECT_NEAR(cut_run.rows[k].amd, exact_run.rows[k].amd, 1e-9 * exact_run.rows[k].amd) << "t = " << exact_run.rows[k].t;
    EXPECT_NEAR(cut_run.rows[k].density_l2_error, exact_run.rows[k].density_l2_error, 1e-9 * exact_run.rows[k].density_l2_error);
  }
  EXPECT_NEAR(cut.min_robot_distance, exact.min_robot_distance, 1e-9);
}

// A shorter cutoff is a speed-for-exactness trade that a scene may make: at 5 bandwidths (3.7e-6 of the
// mass left out) the robots still keep apart, but who passes a single-file section first changes.
TEST(FastPaths, AShortCutoffStaysSafeThoughTrajectoriesDrift) {
  const ScaledRun exact = run_scaled_scene(few_hundred("  kde_cutoff: exact\n"));
  const ScaledRun cut = run_scaled_scene(few_hundred("  kde_cutoff: 5\n  kde_method: cutoff\n"));
  EXPECT_NEAR(cut.rows[1].amd, exact.rows[1].amd, 1e-3 * exact.rows[1].amd);  // t = 0.5 s: still close
  EXPECT_GT(cut.state.min_robot_distance, 1.0);
  EXPECT_EQ(cut.state.contacts_robot_robot, 0);
}

TEST(FastPaths, GridMetricsEqualBruteForceOverAllPairsAndAllWallSegments) {
  const Scene scene = test::scene_from(few_hundred("  kde_cutoff: 5\n"));
  State s = initial_state(scene);
  test::RowLog log;
  run(scene, s, {&log}, 400);  // t = 4 s, a row
  ASSERT_EQ(log.rows.back().t, s.time);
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
  EXPECT_NEAR(log.rows.back().amd, sum / s.active.size(), 1e-12);
  EXPECT_DOUBLE_EQ(log.rows.back().min_robot_distance, min_pair);
  EXPECT_NEAR(log.rows.back().min_wall_distance, min_wall, 1e-12);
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
    return run_scaled_scene(y);
  };
  const ScaledRun one = with(1), two = with(2);
  EXPECT_EQ(two.state.threads, 2);
  EXPECT_TRUE((one.state.pos.array() == two.state.pos.array()).all());
  EXPECT_TRUE((one.state.vel.array() == two.state.vel.array()).all());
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
  std::vector<MetricsRow> in_place_rows;
  auto record = [&] {
    if (const auto row = MetricsRows::record(scene, in_place)) in_place_rows.push_back(*row);
  };
  record();  // t = 0
  while (in_place.step < scene.total_steps()) {
    step(scene, in_place);
    record();
  }
  test::RowLog beside_rows;
  EXPECT_EQ(run(scene, beside, {&beside_rows}), RunOutcome::Completed);
  EXPECT_FALSE(beside.observation_pending);
  EXPECT_EQ(metrics_csv(in_place_rows), metrics_csv(beside_rows.rows));
  EXPECT_EQ(in_place_rows.size(), 21u);
  EXPECT_EQ(in_place.min_robot_distance, beside.min_robot_distance);
  EXPECT_EQ(in_place.min_wall_distance, beside.min_wall_distance);
  EXPECT_EQ(violations_csv_rows(in_place.envelope.events()), violations_csv_rows(beside.envelope.events()));
  EXPECT_EQ(in_place.envelope.closed_count(), beside.envelope.closed_count());
  EXPECT_EQ(in_place.stage_seconds.metrics > 0.0, beside.stage_seconds.metrics > 0.0);
}

}  // namespace
}  // namespace tubeswarm
