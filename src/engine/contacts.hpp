// Box2D's contacts as the independent check of the controller's safety guarantee: every robot-robot or
// robot-wall contact that begins is a violation of Problem 1, recorded with its end, bodies, place,
// penetration depth and normal impulse (docs/safety.md).
#pragma once

#include <string>
#include <vector>

#include "base/geometry.hpp"

namespace tubeswarm {

enum class ContactKind { RobotRobot, RobotWall };
enum class ContactPhase { Begin, End };

struct ContactEvent {
  double time = 0.0;  // [s] end of the step in which it began or ended
  long step = 0;      // that step
  ContactPhase phase = ContactPhase::Begin;
  ContactKind kind = ContactKind::RobotRobot;
  int a = -1;         // robot index
  int b = -1;         // the other robot's index, or -1 for a wall
  int wall_side = -1;     // robot-wall: 0 for p_u, 1 for p_d, 2 for the arena's edge
  int wall_segment = -1;  // robot-wall: the wall polyline's edge, counted from C(0) (Walls::upper(), lower())
  Vec2 where = Vec2::Zero();  // [m] contact point (at the end: the last one Box2D gave)
  double depth = 0.0;    // [m] penetration depth from the manifold; at the end the largest over the contact
  double impulse = 0.0;  // [N s] normal impulse of Box2D's solver; 0 at the begin, at the end the largest
};

// What summary.json needs of every contact event, kept while the events stream to disk.
struct ContactTotals {
  long ended = 0;
  ContactEvent deepest[2];   // per kind (robot-robot, robot-wall): a contact's end, with its impulse, over its begin
  bool any[2] = {false, false};

  void add(const ContactEvent& e);
};

}  // namespace tubeswarm
