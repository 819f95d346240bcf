// Box2D's contacts as the independent check of the controller's safety guarantee: every robot-robot or
// robot-wall contact that begins is a violation of Problem 1, recorded with time, bodies and place.
#pragma once

#include <vector>

#include <box2d/box2d.h>

#include "geometry.hpp"

namespace tubeswarm {

enum class ContactKind { RobotRobot, RobotWall };

struct ContactEvent {
  double time = 0.0;  // [s] end of the step in which it began
  ContactKind kind = ContactKind::RobotRobot;
  int a = -1;         // robot index
  int b = -1;         // the other robot's index, or -1 for a wall
  Vec2 where = Vec2::Zero();  // [m] contact point
};

// A body's user data: robot index + 1, or 0 for the walls.
constexpr uintptr_t kWallTag = 0;

class ContactRecorder : public b2ContactListener {
 public:
  void BeginContact(b2Contact* contact) override;
  // Events begun since the last clear(); their time is the caller's to stamp.
  const std::vector<ContactEvent>& pending() const { return pending_; }
  void clear() { pending_.clear(); }

 private:
  std::vector<ContactEvent> pending_;
};

}  // namespace tubeswarm
