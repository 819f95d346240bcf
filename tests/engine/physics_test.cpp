#include "engine/physics.hpp"

#include <sstream>

#include <gtest/gtest.h>

#include "run/csv_tables.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

// Drives robot 0 at `velocity` for `seconds`; returns its final position and the contacts seen.
std::pair<Vec2, std::vector<ContactEvent>> drive(const Scene& scene, const Vec2& velocity, double seconds) {
  PhysicsWorld world(scene);
  std::vector<ContactEvent> contacts;
  const int steps = static_cast<int>(seconds / 0.01);
  for (int k = 0; k < steps; ++k) {
    world.drive(0, {velocity, 0.0});
    world.step(0.01, 8, 3);
    contacts.insert(contacts.end(), world.contacts().begin(), world.contacts().end());
    world.clear_contacts();
  }
  return {world.position(0), contacts};
}

TEST(ChainWalls, StopARobotDrivenIntoEitherWallOfAStraightTubeFromInside) {
  const Scene s = test::scene_from(test::straight_tube_yaml(10, 2, "    - positions: [[5, 0]]\n"));
  for (double dir : {1.0, -1.0}) {
    const auto [p, contacts] = drive(s, Vec2(0.0, 2.0 * dir), 3.0);
    EXPECT_NEAR(p.y(), dir * 1.5, 0.01) << "the disc should rest against the wall, r_s from it";
    ASSERT_FALSE(contacts.empty());
    EXPECT_EQ(contacts.front().kind, ContactKind::RobotWall);
    EXPECT_EQ(contacts.front().a, 0);
  }
}

TEST(ChainWalls, NameTheSideAndTheEdgeARobotTouchesAndTheEndOfTheContact) {
  const Scene s = test::scene_from(test::straight_tube_yaml(10, 2, "    - positions: [[5.3, 0]]\n"));
  for (double dir : {1.0, -1.0}) {
    PhysicsWorld world(s);
    std::vector<ContactEvent> events;
    for (int k = 0; k < 200; ++k) {  // 1 s towards the wall at 2 m/s, then 1 s back
      world.drive(0, {Vec2(0.0, (k < 100 ? 2.0 : -2.0) * dir), 0.0});
      world.step(0.01, 8, 3);
      events.insert(events.end(), world.contacts().begin(), world.contacts().end());
      world.clear_contacts();
    }
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0].phase, ContactPhase::Begin);
    EXPECT_EQ(events[1].phase, ContactPhase::End);
    for (const ContactEvent& e : events) {
      EXPECT_EQ(e.kind, ContactKind::RobotWall);
      EXPECT_EQ(e.wall_side, dir > 0 ? 0 : 1);
      EXPECT_EQ(e.wall_segment, test::edge_under(dir > 0 ? s.walls.upper() : s.walls.lower(), 5.3));
      // Box2D's point lies halfway into the overlap, which is at most one step's travel (2 cm) deep.
      EXPECT_NEAR(e.where.y(), 2.0 * dir, 0.011);
      EXPECT_NEAR(e.where.x(), 5.3, 1e-4);
      EXPECT_LE(e.depth, 0.021);
    }
    EXPECT_GT(events[0].depth, 0.0);
    EXPECT_GT(events[1].impulse, 0.0);
  }
}

// Zero skin: discs whose centres pass 1.001 x 2 r_s apart never touch, at 0.999 x 2 r_s they do; a disc
// sliding along a wall 1.001 r_s from it never touches (Box2D's default skin of 0.01 m would report both).
TEST(ZeroSkin, DiscsPassingJustApartDoNotTouchAndJustOverlappingDo) {
  for (const double factor : {1.001, 0.999}) {
    const double half = 0.5 * factor;  // half the lateral offset of the centres: the offset is factor x 2 r_s
    std::ostringstream placement;
    placement.precision(17);
    placement << "    - positions: [[2, " << half << "], [8, " << -half << "], [5, " << (3.0 - 0.5 * 1.001) << "]]\n";
    const Scene s = test::scene_from(test::straight_tube_yaml(20, 3, placement.str()));
    PhysicsWorld world(s);
    std::vector<ContactEvent> events;
    for (int k = 0; k < 600; ++k) {  // they pass each other at t = 3 s; robot 2 slides along the upper wall
      world.drive(0, {Vec2(1.0, 0.0), 0.0});
      world.drive(1, {Vec2(-1.0, 0.0), 0.0});
      world.drive(2, {Vec2(1.0, 0.0), 0.0});
      world.step(0.01, 8, 3);
      events.insert(events.end(), world.contacts().begin(), world.contacts().end());
      world.clear_contacts();
    }
    int pair = 0, wall = 0;
    for (const ContactEvent& e : events) {
      if (e.phase != ContactPhase::Begin) continue;
      (e.kind == ContactKind::RobotRobot ? pair : wall)++;
    }
    EXPECT_EQ(pair, factor > 1.0 ? 0 : 1) << factor << " x 2 r_s apart";
    EXPECT_EQ(wall, 0) << "1.001 r_s from the wall";
  }
}

TEST(ContactsCsv, HasOneLinePerBeginOrEndWithItsColumns) {
  ContactEvent begin;
  begin.time = 1.5;
  begin.step = 150;
  begin.kind = ContactKind::RobotWall;
  begin.a = 3;
  begin.wall_side = 1;
  begin.wall_segment = 12;
  begin.where = Vec2(2.5, -1.0);
  begin.depth = 0.001;
  ContactEvent end = begin;
  end.phase = ContactPhase::End;
  end.time = 1.6;
  end.step = 160;
  end.impulse = 0.25;
  EXPECT_EQ(contacts_csv({begin, end}),
            "t,step,event,kind,robot,other,wall_side,wall_segment,x,y,depth,impulse\n"
            "1.5,150,begin,robot_wall,3,,lower,12,2.5,-1,0.001,0\n"
            "1.6,160,end,robot_wall,3,,lower,12,2.5,-1,0.001,0.25\n");
}

TEST(ChainWalls, StopARobotInABendOnTheInnerAndOuterSides) {
  const Scene s = test::scene_from(R"(
tube:
  curve:
    - arc: {from: [0, -10], heading: 0, radius: 10, angle: 180}
  radius: 2
robots:
  placement:
    - positions: [[10, 0]]
)");
  // At (10, 0) the curve heads +y; n_c points to the centre (-x). Drive outwards and inwards.
  const auto [out, c_out] = drive(s, Vec2(2.0, 0.0), 3.0);
  EXPECT_NEAR(out.norm(), 11.5, 0.02);
  EXPECT_FALSE(c_out.empty());
  const auto [in, c_in] = drive(s, Vec2(-2.0, 0.0), 3.0);
  EXPECT_NEAR(in.norm(), 8.5, 0.02);
  EXPECT_FALSE(c_in.empty());
}

TEST(ChainWalls, StopARobotInAClosedLoop) {
  const Scene s = test::scene_from(R"(
tube:
  closed: true
  curve:
    - arc: {from: [0, -10], heading: 0, radius: 10, angle: 360}
  radius: 2
robots:
  placement:
    - positions: [[0, -10]]
)");
  for (double dir : {1.0, -1.0}) {
    const auto [p, contacts] = drive(s, Vec2(0.0, 2.0 * dir), 3.0);
    EXPECT_NEAR(p.norm(), 10.0 - 1.5 * dir, 0.02);
    EXPECT_FALSE(contacts.empty());
  }
}

TEST(Contacts, TwoRobotsDrivenTogetherTouchAndAreRecorded) {
  const Scene s = test::scene_from(test::straight_tube_yaml(10, 2, "    - positions: [[3, 0], [6, 0]]\n"));
  PhysicsWorld world(s);
  std::vector<ContactEvent> contacts;
  for (int k = 0; k < 200; ++k) {
    world.drive(0, {Vec2(1.0, 0.0), 0.0});
    world.drive(1, {Vec2(-1.0, 0.0), 0.0});
    world.step(0.01, 8, 3);
    contacts.insert(contacts.end(), world.contacts().begin(), world.contacts().end());
    world.clear_contacts();
  }
  ASSERT_FALSE(contacts.empty());
  EXPECT_EQ(contacts.front().kind, ContactKind::RobotRobot);
  EXPECT_EQ(contacts.front().a, 0);
  EXPECT_EQ(contacts.front().b, 1);
  EXPECT_NEAR(contacts.front().where.x(), 4.5, 0.05);
  EXPECT_GE((world.position(1) - world.position(0)).norm(), 1.0 - 0.01);  // rigid discs do not pass
}

// Box2D collides the bodies, discs of body_radius, not the safety discs of r_s: two bodies of 0.3 m touch
// when their centres are 0.6 m apart, though the controller's discs overlap long before.
TEST(Contacts, BodiesOfTheirOwnRadiusTouchAtTwiceThatRadius) {
  std::string yaml = test::straight_tube_yaml(10, 2, "    - positions: [[3, 0], [6, 0]]\n");
  yaml.replace(yaml.find("robots:\n"), 8, "robots:\n  body_radius: 0.3\n");
  const Scene s = test::scene_from(yaml);
  PhysicsWorld world(s);
  double touched_at = -1.0;
  for (int k = 0; k < 300 && touched_at < 0.0; ++k) {
    world.drive(0, {Vec2(1.0, 0.0), 0.0});
    world.drive(1, {Vec2(-1.0, 0.0), 0.0});
    world.step(0.01, 8, 3);
    if (!world.contacts().empty()) touched_at = (world.position(1) - world.position(0)).norm();
    world.clear_contacts();
  }
  EXPECT_NEAR(touched_at, 0.6, 0.03);
}

TEST(Physics, AFreeRobotMovesByItsVelocityTimesTheStep) {
  const Scene s = test::scene_from(test::straight_tube_yaml(10, 2, "    - positions: [[3, 0]]\n"));
  PhysicsWorld world(s);
  world.drive(0, {Vec2(1.5, 0.5), 0.0});
  world.step(0.01, 8, 3);
  EXPECT_NEAR(world.position(0).x(), 3.015, 1e-6);
  EXPECT_NEAR(world.position(0).y(), 0.005, 1e-6);
}

}  // namespace
}  // namespace tubeswarm
