// The Box2D world: each robot a dynamic disc of radius robots.body_radius (r_s unless the scene says
// otherwise) whose motion the robot model sets every step; only unicycles turn;
// the walls p_u and p_d as one-sided chain shapes facing the tube's interior. Box2D's own types stay in
// physics.cpp and contact_recorder.*: nothing else sees them.
#pragma once

#include <memory>
#include <numbers>
#include <vector>

#include "base/geometry.hpp"
#include "engine/contacts.hpp"

namespace tubeswarm {

// [m] Box2D's b2_maxTranslation: the most a body moves in one step, whatever its velocity (physics.cpp
// checks it against Box2D's own). The loader refuses v_max x dt above it; a faster body is a runtime fault.
inline constexpr double kMaxStepTranslation = 2.0;
// [rad] Box2D's b2_maxRotation (0.5 pi): the most a body turns in one step. The loader refuses a unicycle's
// max_turn_rate x dt above it.
inline constexpr double kMaxStepRotation = 0.5 * std::numbers::pi;

struct Scene;

// What a body does during one step, as the robot model decides it (robot_model.hpp).
struct BodyMotion {
  Vec2 velocity = Vec2::Zero();  // [m/s] of the disc's centre
  double turn_rate = 0.0;        // [rad/s]
};

class PhysicsWorld {
 public:
  // Bodies at the placed robots' initial positions, turned to `headings` [rad] (all 0 if empty), none yet
  // for the ids reserved for arrivals; bodies that
  // `turn` rotate (the robot model's RobotModelSpec::turns), the others keep their angle.
  explicit PhysicsWorld(const Scene& scene, const std::vector<double>& headings = {}, bool turn = false);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  void drive(int robot, const BodyMotion& motion);
  void step(double dt, int velocity_iterations, int position_iterations);
  Vec2 position(int robot) const;
  double heading(int robot) const;  // [rad] the body's angle, 0 at the start
  // The robot leaves the world (Assumption 4).
  void remove(int robot);
  // A robot out of the world enters it, at rest (robots.inflow, robots.recycle).
  void add(int robot, const Vec2& centre, double heading);
  // Is the robot's body in the world (false once it has left)?
  bool present(int robot) const;
  // Is the robot touching another robot or a wall now (a contact of Box2D's, touching after the last step)?
  bool touching(int robot) const;
  // Contacts begun or ended since the last clear_contacts().
  const std::vector<ContactEvent>& contacts() const;
  void clear_contacts();

 private:
  struct Box2d;
  std::unique_ptr<Box2d> box2d_;
};

}  // namespace tubeswarm
