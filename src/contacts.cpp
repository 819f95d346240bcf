#include "contacts.hpp"

#include <utility>

namespace tubeswarm {

void ContactRecorder::BeginContact(b2Contact* contact) {
  const uintptr_t ta = contact->GetFixtureA()->GetBody()->GetUserData().pointer;
  const uintptr_t tb = contact->GetFixtureB()->GetBody()->GetUserData().pointer;
  b2WorldManifold manifold;
  contact->GetWorldManifold(&manifold);
  const int points = contact->GetManifold()->pointCount;
  const Vec2 where = points > 0 ? Vec2(manifold.points[0].x, manifold.points[0].y)
                                : Vec2(contact->GetFixtureA()->GetBody()->GetPosition().x,
                                       contact->GetFixtureA()->GetBody()->GetPosition().y);
  ContactEvent e;
  e.where = where;
  if (ta != kWallTag && tb != kWallTag) {
    e.kind = ContactKind::RobotRobot;
    e.a = static_cast<int>(std::min(ta, tb)) - 1;
    e.b = static_cast<int>(std::max(ta, tb)) - 1;
  } else {
    e.kind = ContactKind::RobotWall;
    e.a = static_cast<int>(ta != kWallTag ? ta : tb) - 1;
  }
  pending_.push_back(e);
}

}  // namespace tubeswarm
