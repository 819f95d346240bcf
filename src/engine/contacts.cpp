#include "engine/contacts.hpp"

#include <string>

namespace tubeswarm {

void ContactTotals::add(const ContactEvent& e) {
  ended += e.phase == ContactPhase::End;
  const int k = e.kind == ContactKind::RobotRobot ? 0 : 1;
  if (!any[k] || e.depth >= deepest[k].depth) deepest[k] = e;
  any[k] = true;
}

}  // namespace tubeswarm
