#include "engine/contact_recorder.hpp"

#include <algorithm>
#include <utility>

namespace tubeswarm {

namespace {

// The deepest point of the contact's manifold: where, and the penetration (minus the smallest separation).
std::pair<Vec2, double> deepest(b2Contact* contact) {
  b2WorldManifold manifold;
  contact->GetWorldManifold(&manifold);
  const int points = contact->GetManifold()->pointCount;
  if (points == 0) {
    const b2Vec2 p = contact->GetFixtureA()->GetBody()->GetPosition();
    return {Vec2(p.x, p.y), 0.0};
  }
  int k = 0;
  for (int i = 1; i < points; ++i)
    if (manifold.separations[i] < manifold.separations[k]) k = i;
  return {Vec2(manifold.points[k].x, manifold.points[k].y), std::max(0.0, -static_cast<double>(manifold.separations[k]))};
}

}  // namespace

ContactEvent ContactRecorder::describe(b2Contact* contact) const {
  const uintptr_t ta = contact->GetFixtureA()->GetBody()->GetUserData().pointer;
  const uintptr_t tb = contact->GetFixtureB()->GetBody()->GetUserData().pointer;
  ContactEvent e;
  std::tie(e.where, e.depth) = deepest(contact);
  if (ta != kWallTag && tb != kWallTag) {
    e.kind = ContactKind::RobotRobot;
    e.a = static_cast<int>(std::min(ta, tb)) - 1;
    e.b = static_cast<int>(std::max(ta, tb)) - 1;
  } else {
    e.kind = ContactKind::RobotWall;
    e.a = static_cast<int>(ta != kWallTag ? ta : tb) - 1;
    const bool wall_is_a = ta == kWallTag;
    b2Fixture* wall = wall_is_a ? contact->GetFixtureA() : contact->GetFixtureB();
    const int child = wall_is_a ? contact->GetChildIndexA() : contact->GetChildIndexB();
    e.wall_side = static_cast<int>(wall->GetUserData().pointer) - 1;
    e.wall_segment = e.wall_side == 1 ? lower_vertices_ - 2 - child : child;  // p_u and the arena run forwards
    if (e.wall_segment < 0) e.wall_segment += lower_vertices_;  // a closed loop's closing edge
  }
  return e;
}

void ContactRecorder::BeginContact(b2Contact* contact) {
  ContactEvent e = describe(contact);
  e.phase = ContactPhase::Begin;
  open_[contact] = e;
  pending_.push_back(e);
}

void ContactRecorder::PostSolve(b2Contact* contact, const b2ContactImpulse* impulse) {
  const auto it = open_.find(contact);
  if (it == open_.end()) return;
  ContactEvent& e = it->second;
  for (int i = 0; i < impulse->count; ++i) e.impulse = std::max(e.impulse, static_cast<double>(impulse->normalImpulses[i]));
  const auto [where, depth] = deepest(contact);
  if (contact->GetManifold()->pointCount > 0) e.where = where;
  e.depth = std::max(e.depth, depth);
}

void ContactRecorder::EndContact(b2Contact* contact) {
  const auto it = open_.find(contact);
  if (it == open_.end()) return;
  ContactEvent e = it->second;
  e.phase = ContactPhase::End;
  open_.erase(it);
  pending_.push_back(e);
}

}  // namespace tubeswarm
