// The envelope watch and the stall watch (src/engine/safety.cpp), and the event files through whole runs.
#include "engine/safety.hpp"

#include <gtest/gtest.h>

#include "run/csv_tables.hpp"
#include "scripted.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

TEST(SafetyWatch, OpensAnIntervalKeepsItsWorstAndClosesItWhenNotSeen) {
  SafetyWatch w;
  w.observe(EnvelopeKind::Wall, 3, -1, 0.54, 0.5, Vec2(1, 0), 10, 0.10);
  w.end_step(10);
  w.observe(EnvelopeKind::Wall, 3, -1, 0.48, 0.5, Vec2(2, 0), 11, 0.11);
  w.end_step(11);
  w.observe(EnvelopeKind::Wall, 3, -1, 0.52, 0.5, Vec2(3, 0), 12, 0.12);
  w.end_step(12);
  EXPECT_EQ(w.open(), 1);
  w.end_step(13);  // not seen in step 13: closed
  EXPECT_EQ(w.open(), 0);
  w.observe(EnvelopeKind::Wall, 3, -1, 0.53, 0.5, Vec2(4, 0), 20, 0.20);  // a new interval
  w.end_step(20);
  const std::vector<EnvelopeEvent> events = w.events();
  ASSERT_EQ(events.size(), 2u);
  const EnvelopeEvent& e = events[0];
  EXPECT_EQ(e.start_step, 10);
  EXPECT_EQ(e.end_step, 12);
  EXPECT_DOUBLE_EQ(e.worst, 0.48);
  EXPECT_DOUBLE_EQ(e.worst_time, 0.11);
  EXPECT_EQ(e.where, Vec2(2, 0));
  EXPECT_TRUE(e.breach());
  EXPECT_FALSE(events[1].breach());  // 0.53 >= 0.5: a near miss
}

TEST(SafetyWatch, KeepsKindsAndPairsApart) {
  SafetyWatch w;
  w.observe(EnvelopeKind::RobotRobot, 1, 2, 0.99, 1.0, Vec2::Zero(), 1, 0.01);
  w.observe(EnvelopeKind::RobotRobot, 1, 3, 1.02, 1.0, Vec2::Zero(), 1, 0.01);
  w.observe(EnvelopeKind::SectionWall, 1, -1, 0.51, 0.5, Vec2::Zero(), 1, 0.01);
  w.end_step(1);
  EXPECT_EQ(w.events().size(), 3u);
  EXPECT_EQ(w.open(), 3);
  const std::string csv = violations_csv(w.events());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "kind,level,robot,other,start,end,start_step,end_step,worst,bound,worst_t,x,y");
  EXPECT_NE(csv.find("\nrobot_robot,breach,1,2,0.01,0.01,1,1,0.99,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nrobot_robot,near_miss,1,3,"), std::string::npos);
  EXPECT_NE(csv.find("\nsection_wall,near_miss,1,,"), std::string::npos);
}

TEST(StallWatch, FlagsARobotThatStaysWithinReachForTheTimeAndEndsWhenItMovesOn) {
  StallWatch w;
  w.reset(2);
  const double reach = 0.5, seconds = 5.0;
  for (int k = 0; k <= 800; ++k) {  // 8 s at dt = 0.01
    const double t = 0.01 * k;
    w.observe(0, Vec2(0.01 * t, 0.0), 0.0, t, reach, seconds);  // 0.01 m/s: stalled from t = 5 s on
    w.observe(1, Vec2(1.0 * t, 0.0), t, t, reach, seconds);     // 1 m/s: never
  }
  ASSERT_EQ(w.stalls().size(), 1u);
  EXPECT_EQ(w.stalls()[0].robot, 0);
  EXPECT_DOUBLE_EQ(w.stalls()[0].since, 0.0);
  EXPECT_TRUE(std::isnan(w.stalls()[0].until));
  EXPECT_TRUE(w.stalled(0));
  EXPECT_EQ(w.stalled_now(), 1);
  w.observe(0, Vec2(2.0, 0.0), 0.0, 8.01, reach, seconds);  // moved on
  EXPECT_DOUBLE_EQ(w.stalls()[0].until, 8.01);
  EXPECT_EQ(w.stalled_now(), 0);
}

TEST(StallWatch, StallsCsvHasOneLinePerStallAndNanWhileStillStalled) {
  StallWatch w;
  w.reset(1);
  for (int k = 0; k <= 600; ++k) w.observe(0, Vec2(1.5, -0.25), 1.5, 0.01 * k, 0.5, 5.0);
  EXPECT_EQ(stalls_csv(w.stalls()), "robot,since,until,x,y,l\n0,0,nan,1.5,-0.25,1.5\n");
}

TEST(StallWatch, ARobotThatLeavesTheTubeEndsItsStall) {
  StallWatch w;
  w.reset(1);
  for (int k = 0; k <= 600; ++k) w.observe(0, Vec2::Zero(), 0.0, 0.01 * k, 0.5, 5.0);
  ASSERT_TRUE(w.stalled(0));
  w.left(0, 6.5);
  EXPECT_FALSE(w.stalled(0));
  EXPECT_DOUBLE_EQ(w.stalls()[0].until, 6.5);
}

// A scripted collision: robot 0 driven at 1 m/s into robot 1, which stands still, for 2.5 s, then backed off.
TEST(WatchSafety, SeesTheBreachBox2DSeesWithTheNearMissesAroundItAndEveryStepsMinimum) {
  const Scene scene = test::scene_from(test::straight_tube_yaml(30, 3, "    - positions: [[3, 0], [6, 0]]\n",
                                                                "safety: {margin: 0.1}\nsimulation: {duration: 4}\n"));
  State state = initial_state(scene);
  while (state.step < scene.total_steps())
    test::scripted_step(scene, state, [](State& st) {
      st.vel.col(0) = Vec2(st.time < 2.5 ? 1.0 : -1.0, 0.0);
      st.vel.col(1).setZero();
    });
  ASSERT_EQ(state.contact_events.size(), 2u) << "one contact: its begin and its end";
  const ContactEvent& begin = state.contact_events[0];
  const ContactEvent& end = state.contact_events[1];
  EXPECT_EQ(begin.phase, ContactPhase::Begin);
  EXPECT_EQ(end.phase, ContactPhase::End);
  EXPECT_EQ(begin.kind, ContactKind::RobotRobot);
  EXPECT_EQ(begin.a, 0);
  EXPECT_EQ(begin.b, 1);
  EXPECT_NEAR(begin.time, 2.0, 0.02);  // the 2 m gap closed at 1 m/s
  EXPECT_NEAR(end.time, 2.5, 0.03);  // Box2D ends it in the step after the one that backs off
  EXPECT_GT(end.impulse, 0.0) << "Box2D's solver pushed them apart";
  EXPECT_GE(end.depth, begin.depth);
  EXPECT_LT(end.depth, 0.05);
  EXPECT_EQ(state.contacts_robot_robot, 1);

  // The watch: one interval of the pair within the margin, a breach, whose worst is the run's minimum.
  const std::vector<EnvelopeEvent> events = state.envelope.events();
  ASSERT_EQ(events.size(), 1u);
  const EnvelopeEvent& e = events[0];
  EXPECT_EQ(e.kind, EnvelopeKind::RobotRobot);
  EXPECT_TRUE(e.breach());
  EXPECT_NEAR(e.start, 1.9, 0.02);  // within 2 r_s + 0.1 m from 1.9 s on
  EXPECT_NEAR(e.end, 2.6, 0.03);
  EXPECT_DOUBLE_EQ(e.worst, state.min_robot_distance) << "the watch and the running minimum see every step alike";
  EXPECT_LT(e.worst, 1.0);
}

// Closed intervals and ended stalls leave memory as a run streams them; the summary's totals stay whole.
TEST(SafetyWatch, TotalsOutliveTheIntervalsTakenOut) {
  SafetyWatch w;
  w.observe(EnvelopeKind::Wall, 1, -1, 0.45, 0.5, Vec2(1, 0), 1, 0.01);  // a breach, closed at step 2
  w.end_step(1);
  w.end_step(2);
  w.observe(EnvelopeKind::Wall, 2, -1, 0.55, 0.5, Vec2(2, 0), 3, 0.03);  // a near miss, still open
  w.end_step(3);
  ASSERT_EQ(w.take_closed().size(), 1u);
  EXPECT_EQ(w.closed_count(), 0u);
  const EnvelopeTotals t = w.totals(EnvelopeKind::Wall);
  EXPECT_EQ(t.breaches, 1);
  EXPECT_EQ(t.near_misses, 1) << "the open interval counts";
  EXPECT_DOUBLE_EQ(t.worst.worst, 0.45) << "the worst was taken out, and is still known";
  ASSERT_EQ(w.events().size(), 1u);
  EXPECT_EQ(w.events()[0].a, 2);
}

TEST(StallWatch, TheLongestStallsCountThoseGoingOnUpToNow) {
  StallWatch w;
  w.reset(3);
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.01 * k;
    w.observe(0, Vec2(0, 0), 0.0, t, 0.1, 1.0);                               // stalls from 0 s on, never ends
    w.observe(1, Vec2(k < 300 ? 0.0 : k, 0), 0.0, t, 0.1, 1.0);             // stalls 0 .. 3 s, then moves on
    if (k < 500) w.observe(2, Vec2(0, 0), 0.0, t, 0.1, 1.0);                // stalls 0 .. 5 s, then leaves
    if (k == 500) w.left(2, t);
  }
  EXPECT_EQ(w.count(), 3);
  EXPECT_EQ(w.take_ended().size(), 2u);
  const std::vector<Stall> longest = w.longest(10.0);
  ASSERT_EQ(longest.size(), 3u);
  EXPECT_EQ(longest[0].robot, 0);  // 10 s and going on
  EXPECT_TRUE(std::isnan(longest[0].until));
  EXPECT_EQ(longest[1].robot, 2);  // 5 s
  EXPECT_EQ(longest[2].robot, 1);  // 3 s
}

}  // namespace
}  // namespace tubeswarm
