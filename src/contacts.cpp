#include "contacts.hpp"

#include <string>

#include "metrics.hpp"

namespace tubeswarm {

const char* const kContactColumns = "t,step,event,kind,robot,other,wall_side,wall_segment,x,y,depth,impulse";

std::string contacts_csv(const std::vector<ContactEvent>& events) {
  return std::string(kContactColumns) + '\n' + contacts_csv_rows(events);
}

void ContactTotals::add(const ContactEvent& e) {
  ended += e.phase == ContactPhase::End;
  const int k = e.kind == ContactKind::RobotRobot ? 0 : 1;
  if (!any[k] || e.depth >= deepest[k].depth) deepest[k] = e;
  any[k] = true;
}

std::string contacts_csv_rows(const std::vector<ContactEvent>& events) {
  std::string out;
  for (const ContactEvent& e : events) {
    append_number(out, e.time);
    out += ',' + std::to_string(e.step) + (e.phase == ContactPhase::Begin ? ",begin," : ",end,");
    out += e.kind == ContactKind::RobotRobot ? "robot_robot," : "robot_wall,";
    out += std::to_string(e.a) + ',' + (e.b >= 0 ? std::to_string(e.b) : "") + ',';
    out += e.wall_side == 0 ? "upper," : e.wall_side == 1 ? "lower," : e.wall_side == 2 ? "arena," : ",";
    out += (e.wall_segment >= 0 ? std::to_string(e.wall_segment) : "") + ',';
    for (double v : {e.where.x(), e.where.y(), e.depth}) {
      append_number(out, v);
      out += ',';
    }
    append_number(out, e.impulse);
    out += '\n';
  }
  return out;
}

}  // namespace tubeswarm
