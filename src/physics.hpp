// The Box2D world: each robot a dynamic disc of radius r_s whose velocity the controller sets every step,
// the walls p_u and p_d as one-sided chain shapes facing the tube's interior.
#pragma once

#include <memory>
#include <vector>

#include <box2d/box2d.h>

#include "contacts.hpp"
#include "scene.hpp"

namespace tubeswarm {

class PhysicsWorld {
 public:
  explicit PhysicsWorld(const Scene& scene);
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  void set_velocity(int robot, const Vec2& v);
  void step(double dt, int velocity_iterations, int position_iterations);
  Vec2 position(int robot) const;
  // The robot leaves the world (Assumption 4).
  void remove(int robot);
  // Is the robot's body in the world (false once it has left)?
  bool present(int robot) const { return bodies_[static_cast<size_t>(robot)] != nullptr; }
  // Is the robot touching another robot or a wall now (a contact of Box2D's, touching after the last step)?
  bool touching(int robot) const;
  // Contacts begun or ended since the last clear_contacts().
  const std::vector<ContactEvent>& contacts() const { return recorder_.pending(); }
  void clear_contacts() { recorder_.clear(); }

 private:
  std::unique_ptr<b2World> world_;
  std::vector<b2Body*> bodies_;  // nullptr once a robot has left
  ContactRecorder recorder_;
};

}  // namespace tubeswarm
