// Arrivals and recycling (src/engine/inflow.cpp) against counts worked out from the schedule: regular
// arrivals at the rate's integral, ids taken in order and never reused, a blocked entrance deferring or
// refusing, and recycled robots keeping their ids and counting laps.
#include "engine/inflow.hpp"

#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

// A straight tube along +x, `radius` in half-width, fed by `inflow` (a YAML mapping), no robots placed.
std::string fed_tube(double length, double radius, const std::string& inflow, const std::string& extra = "") {
  return "tube:\n  curve:\n    - line: {from: [0, 0], to: [" + std::to_string(length) + ", 0]}\n  radius: " +
         std::to_string(radius) + "\nrobots:\n  inflow: " + inflow + "\n" + extra;
}

TEST(Arrivals, RegularArrivalsComeAtTheRatesIntegralAndTakeTheReservedIdsInOrder) {
  // 2 robots/s for 10 s into a tube wide enough that the entrance never blocks: one arrival every 0.5 s.
  const Scene s = test::scene_from(fed_tube(60, 3, "{rate: 2}", "simulation: {duration: 10}\n"));
  EXPECT_EQ(s.placed_count(), 0);
  EXPECT_EQ(s.inflow.capacity, 21) << "floor(2 x 10) + 1 ids reserved";
  State st = initial_state(s);
  EXPECT_TRUE(st.active.empty());
  std::set<int> seen;
  int entered_before = 0;
  for (long k = 0; k < s.total_steps(); ++k) {
    step(s, st);
    const long expected = static_cast<long>(std::floor(2.0 * st.time + 1e-9));
    ASSERT_EQ(st.inflow.totals.arrivals, expected) << "t = " << st.time;
    for (int i : st.active) seen.insert(i);
    ASSERT_GE(st.inflow.totals.entered, entered_before);
    entered_before = static_cast<int>(st.inflow.totals.entered);
  }
  EXPECT_EQ(st.inflow.totals.arrivals, 20);
  EXPECT_EQ(st.inflow.totals.entered, 20) << "nothing blocked the entrance";
  EXPECT_EQ(st.inflow.totals.deferred, 0);
  EXPECT_EQ(seen.size(), 20u);
  EXPECT_EQ(*seen.begin(), 0);
  EXPECT_EQ(*seen.rbegin(), 19) << "ids in arrival order, none skipped";
  EXPECT_EQ(st.inflow.waiting[20], 1) << "the id left over waits, out of the world";
  EXPECT_TRUE(std::isnan(st.pos(0, 20))) << "an id that never entered is nowhere";
  EXPECT_FALSE(st.physics->present(20));
  EXPECT_EQ(st.contacts_robot_robot + st.contacts_robot_wall, 0);
}

TEST(Arrivals, AScheduleChangesTheRateAtItsRows) {
  // 1/s for 4 s, none for 4 s, 3/s for 2 s: 4 + 0 + 6 arrivals.
  const Scene s = test::scene_from(fed_tube(80, 4, "{schedule: [[0, 1], [4, 0], [8, 3]]}", "simulation: {duration: 10}\n"));
  State st = initial_state(s);
  long at_8 = -1;
  for (long k = 0; k < s.total_steps(); ++k) {
    step(s, st);
    if (std::abs(st.time - 8.0) < 1e-9) at_8 = st.inflow.totals.arrivals;
  }
  EXPECT_EQ(at_8, 4);
  EXPECT_EQ(st.inflow.totals.arrivals, 10);
}

TEST(Arrivals, ABlockedEntranceDefersArrivalsInOrderOrRefusesThem) {
  // 20 robots/s into a tube with one slot (half-width 1.2 m: 2.4 m across, a 1.1 m slot spacing fits 1 or 2):
  // most arrivals find the slots taken.
  for (const std::string policy : {"defer", "refuse"}) {
    const Scene s = test::scene_from(
        fed_tube(30, 1.2, "{rate: 20, when_blocked: " + policy + "}", "simulation: {duration: 5}\n"));
    State st = initial_state(s);
    for (long k = 0; k < s.total_steps(); ++k) step(s, st);
    const InflowState::Totals& t = st.inflow.totals;
    EXPECT_EQ(t.arrivals + t.refused, 100) << policy << ": every arrival is counted once";
    if (policy == "defer") {
      EXPECT_EQ(t.refused, 0);
      EXPECT_GT(t.deferred, 0);
      EXPECT_EQ(t.entered + static_cast<long>(st.inflow.queue.size()), t.arrivals) << "waiting or entered";
      EXPECT_GT(st.inflow.queue.size(), 50u) << "the entrance takes far fewer than 20 a second";
    } else {
      EXPECT_GT(t.refused, 50);
      EXPECT_EQ(t.deferred, 0);
      EXPECT_EQ(t.entered, t.arrivals);
    }
    EXPECT_EQ(st.contacts_robot_robot + st.contacts_robot_wall, 0) << policy;
  }
}

TEST(Arrivals, RefusingSeatsEveryArrivalThatFindsASlotFreeEvenSeveralInAStep) {
  // 200 robots/s for 0.05 s into a 20 m wide entrance (18 slots): two a step, none blocked.
  for (const std::string policy : {"defer", "refuse"}) {
    const Scene s = test::scene_from(fed_tube(40, 10, "{rate: 200, when_blocked: " + policy + "}", "simulation: {duration: 0.05}\n"));
    State st = initial_state(s);
    for (long k = 0; k < s.total_steps(); ++k) step(s, st);
    EXPECT_EQ(st.inflow.totals.entered, 10) << policy;
    EXPECT_EQ(st.inflow.totals.refused, 0) << policy;
  }
}

TEST(Arrivals, TheRateIsIntegratedExactlyAcrossUntilAndScheduleRowsWithinAStep) {
  // 1000 robots/s until 5 ms, half a step of 10 ms: exactly 5 arrivals, none made up nor refused.
  const Scene s = test::scene_from(fed_tube(40, 10, "{rate: 1000, until: 0.005}", "simulation: {duration: 0.1}\n"));
  EXPECT_EQ(s.inflow.capacity, 6);
  EXPECT_DOUBLE_EQ(s.inflow.rate_integral(0.0, 0.01), 5.0);
  EXPECT_DOUBLE_EQ(s.inflow.rate_integral(0.004, 0.1), 1.0);
  State st = initial_state(s);
  for (long k = 0; k < s.total_steps(); ++k) step(s, st);
  EXPECT_EQ(st.inflow.totals.arrivals, 5);
  EXPECT_EQ(st.inflow.totals.refused, 0);
  const Scene rows = test::scene_from(fed_tube(40, 10, "{schedule: [[0, 100], [0.015, 300], [0.035, 0]]}"));
  EXPECT_NEAR(rows.inflow.rate_integral(0.01, 0.02), 100 * 0.005 + 300 * 0.005, 1e-12);
  EXPECT_NEAR(rows.inflow.rate_integral(0.0, 1.0), 100 * 0.015 + 300 * 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(rows.inflow.rate_at(0.02), 300.0);
  EXPECT_DOUBLE_EQ(rows.inflow.rate_at(0.5), 0.0);
}

// Every robot that enters is a whole body's clearance from every body already in the tube, bodies larger
// than their safety discs included, whatever the model.
TEST(Arrivals, AnEnteringBodyNeverOverlapsOneInTheTube) {
  for (const std::string model : {"single_integrator", "double_integrator", "unicycle"}) {
    const Scene s = test::scene_from(fed_tube(
        20, 1.6, "{rate: 30}\n  safety_radius: 0.4\n  avoidance_radius: 0.6\n  body_radius: 0.5\n  model: " + model,
        "simulation: {duration: 12}\n"));
    State st = initial_state(s);
    long entries = 0;
    for (long k = 0; k < s.total_steps(); ++k) {
      step(s, st);
      for (int i : st.inflow.entered) {
        ++entries;
        for (int j : st.active)
          if (j != i) ASSERT_GE((st.centre.col(i) - st.centre.col(j)).norm(), 2 * 0.5) << model << ": " << i << " onto " << j;
      }
    }
    EXPECT_GT(entries, 3) << model;
    EXPECT_GT(st.inflow.queue.size(), 100u) << model << ": the entrance was the bottleneck";
  }
}

TEST(Recycling, AnExitedRobotReentersWithItsIdAndCountsALap) {
  // Four robots in a 12 m tube, recycled for 40 s: each covers the tube in about 6 s at k1 = 2, so several laps.
  const Scene s = test::scene_from(test::straight_tube_yaml(
      12, 3, "    - positions: [[2, -1.5], [2, 0], [2, 1.5], [4, 0]]\n  recycle: true\n", "simulation: {duration: 40}\n"));
  EXPECT_EQ(s.robot_count(), 4) << "recycling reserves no ids";
  State st = initial_state(s);
  for (long k = 0; k < s.total_steps(); ++k) {
    step(s, st);
    ASSERT_EQ(st.active.size() + st.inflow.queue.size(), 4u) << "t = " << st.time << ": no robot lost or made";
  }
  long laps = 0;
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(st.inflow.laps[i], 3) << "robot " << i;
    laps += st.inflow.laps[i];
    EXPECT_EQ(st.left[i], 0) << "a recycled robot never leaves for good";
  }
  EXPECT_EQ(st.exited(), laps) << "every lap is an exit";
  EXPECT_EQ(st.inflow.totals.recycled, laps);
  EXPECT_EQ(st.exits.size(), static_cast<size_t>(laps));
  for (size_t k = 1; k < st.exits.size(); ++k) EXPECT_LE(st.exits[k - 1], st.exits[k]) << "exits in time order";
  EXPECT_EQ(st.contacts_robot_robot + st.contacts_robot_wall, 0);
}

TEST(Arrivals, PoissonArrivalsFollowTheSeedAndAverageTheRate) {
  // 5 robots/s for 100 s: 500 expected, sd 22.4; two seeds differ.
  long counts[2];
  for (int seed : {1, 2}) {
    const Scene s = test::scene_from(
        fed_tube(30, 8, "{rate: 5, arrivals: poisson, when_blocked: refuse}",
                 "simulation: {duration: 100, seed: " + std::to_string(seed) + "}\ncontroller: {type: baseline}\n"));
    State st = initial_state(s);
    for (long k = 0; k < s.total_steps(); ++k) step(s, st);
    counts[seed - 1] = st.inflow.totals.arrivals + st.inflow.totals.refused;
    EXPECT_NEAR(static_cast<double>(counts[seed - 1]), 500.0, 4.5 * std::sqrt(500.0)) << "seed " << seed;
  }
  EXPECT_NE(counts[0], counts[1]);
}

}  // namespace
}  // namespace tubeswarm
