// The step's stages and the run loop (src/engine/simulation.cpp) against values worked out by hand: exit times,
// removal from Box2D, a loop without exit, minima taken every step, and contacts counted end to end.
#include "engine/simulation.hpp"
#include "run/run.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "observers.hpp"
#include "scripted.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

// One baseline robot on the centre line of a straight tube 2 m in half-width: d_t = 2 m > r_a, no neighbour,
// so u2 = u3 = 0 and v = u1 = k1 t_c. It covers k1 dt a step and leaves at the first step with x >= L.
// A body velocity Box2D would clip (more than b2_maxTranslation in a step) is a runtime fault before the
// Box2D step, never a silently slower robot. The loader refuses such noise; a scene changed after it is
// how a test gets one.
TEST(Faults, AVelocityBeyondWhatBox2DMovesIsAFaultNotASilentClip) {
  Scene s = test::scene_from(test::straight_tube_yaml(20, 2, "    - positions: [[2, 0]]\n"));
  s.robots.velocity_noise = 1e4;
  State st = initial_state(s);
  EXPECT_EQ(run(s, st, {}), RunOutcome::Fault);
  EXPECT_EQ(st.fault.stage, "control");
  EXPECT_NE(st.fault.what.find("b2_maxTranslation"), std::string::npos) << st.fault.what;
}

TEST(Exits, ARobotAtK1LeavesAtTheFirstStepWhereItsLReachesL) {
  for (const double k1 : {2.0, 1.3}) {
    const Scene s = test::scene_from(test::straight_tube_yaml(
        20, 2, "    - positions: [[3, 0]]\n",
        "controller: {type: baseline, k1: " + std::to_string(k1) + "}\nsimulation: {duration: 20}\n"));
    State st = initial_state(s);
    run(s, st);
    const double expected = std::ceil((20.0 - 3.0) / (k1 * 0.01) - 1e-9) * 0.01;  // 8.50 s at k1 = 2
    EXPECT_NEAR(st.exit_time[0], expected, 0.0101) << "k1 = " << k1;  // Box2D's floats: at most a step apart
    EXPECT_TRUE(st.active.empty());
    EXPECT_FALSE(st.physics->present(0)) << "an exited robot leaves the Box2D world (Assumption 4)";
    EXPECT_EQ(st.exited(), 1);
  }
}

TEST(Exits, AnExitedRobotNoLongerMovesNorCounts) {
  const Scene s = test::scene_from(test::straight_tube_yaml(
      10, 2, "    - positions: [[8, 0], [2, 0]]\n", "controller: {type: baseline}\nsimulation: {duration: 3}\n"));
  State st = initial_state(s);
  while (std::isnan(st.exit_time[0])) step(s, st);
  EXPECT_NEAR(st.exit_time[0], 1.0, 0.0101);  // 2 m at 2 m/s
  const Vec2 left_at = st.pos.col(0);
  test::RowLog log;
  run(s, st, {&log});
  EXPECT_EQ(st.pos.col(0), left_at);
  EXPECT_EQ(st.active, std::vector<int>{1});
  EXPECT_EQ(log.rows.back().in_tube, 1);
  EXPECT_EQ(log.rows.back().exited, 1);
}

TEST(Exits, NoRobotEverLeavesAClosedLoop) {
  // A ring 6 pi = 18.85 m long at k1 = 1 m/s: 40 s is two laps and a bit.
  const Scene s = test::scene_from(R"(
tube:
  closed: true
  curve:
    - arc: {from: [0, -3], heading: 0, radius: 3, angle: 360}
  radius: 1
robots:
  placement:
    - positions: [[0, -3]]
controller: {type: baseline, k1: 1}
simulation: {duration: 40}
)");
  State st = initial_state(s);
  double l_travelled = 0.0, last_l = st.coord[0].l;
  while (st.step < s.total_steps()) {
    step(s, st);
    double dl = st.coord[0].l - last_l;
    if (dl < -0.5 * s.tube.length()) dl += s.tube.length();  // wrapped past l = L = 0
    l_travelled += dl;
    last_l = st.coord[0].l;
  }
  EXPECT_EQ(st.exited(), 0);
  EXPECT_TRUE(st.physics->present(0));
  EXPECT_GT(l_travelled, 2.0 * s.tube.length()) << "the robot went round twice";
  EXPECT_NEAR(l_travelled, 40.0, 1.0);
}

// Robot 0 driven at robot 1 and back, so that their closest approach falls between two output steps.
TEST(Minima, AMinimumBetweenOutputStepsIsTheOneReported) {
  const Scene s = test::scene_from(test::straight_tube_yaml(30, 3, "    - positions: [[3, 0], [5.5, 0]]\n",
                                                            "output: {every: 100}\nsimulation: {duration: 3}\n"));
  State st = initial_state(s);
  std::vector<MetricsRow> rows;
  double true_min = INFINITY;
  while (st.step < s.total_steps()) {
    test::scripted_step(s, st, [](State& state) {
      state.vel.col(0) = Vec2(state.time < 1.37 ? 1.0 : -1.0, 0.0);  // turns at step 137
      state.vel.col(1).setZero();
    }, &rows);
    true_min = std::min(true_min, (st.pos.col(0) - st.pos.col(1)).norm());
  }
  EXPECT_NEAR(true_min, 2.5 - 1.37, 0.011);
  EXPECT_DOUBLE_EQ(st.min_robot_distance, true_min);
  ASSERT_FALSE(rows.empty());
  for (const MetricsRow& r : rows) EXPECT_GT(r.min_robot_distance, true_min + 0.3) << "t = " << r.t;
}

}  // namespace
}  // namespace tubeswarm
