#include "physics.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

// Drives robot 0 at `velocity` for `seconds`; returns its final position and the contacts seen.
std::pair<Vec2, std::vector<ContactEvent>> drive(const Scene& scene, const Vec2& velocity, double seconds) {
  PhysicsWorld world(scene);
  std::vector<ContactEvent> contacts;
  const int steps = static_cast<int>(seconds / 0.01);
  for (int k = 0; k < steps; ++k) {
    world.set_velocity(0, velocity);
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
    world.set_velocity(0, Vec2(1.0, 0.0));
    world.set_velocity(1, Vec2(-1.0, 0.0));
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

TEST(Physics, AFreeRobotMovesByItsVelocityTimesTheStep) {
  const Scene s = test::scene_from(test::straight_tube_yaml(10, 2, "    - positions: [[3, 0]]\n"));
  PhysicsWorld world(s);
  world.set_velocity(0, Vec2(1.5, 0.5));
  world.step(0.01, 8, 3);
  EXPECT_NEAR(world.position(0).x(), 3.015, 1e-6);
  EXPECT_NEAR(world.position(0).y(), 0.005, 1e-6);
}

}  // namespace
}  // namespace tubeswarm
