#include "safety.hpp"

#include "metrics.hpp"

namespace tubeswarm {

void SafetyWatch::observe(EnvelopeKind kind, int a, int b, double value, double bound, const Vec2& where, long step,
                          double t) {
  const auto key = std::make_tuple(static_cast<int>(kind), a, b);
  const auto it = open_.find(key);
  if (it == open_.end()) {
    open_.emplace(key, events_.size());
    events_.push_back({kind, a, b, step, step, t, t, value, bound, where, t});
    return;
  }
  EnvelopeEvent& e = events_[it->second];
  e.end_step = step;
  e.end = t;
  if (value < e.worst) {
    e.worst = value;
    e.where = where;
    e.worst_time = t;
  }
}

void SafetyWatch::end_step(long step) {
  std::erase_if(open_, [&](const auto& entry) { return events_[entry.second].end_step < step; });
}

void StallWatch::reset(int robots) {
  const size_t n = static_cast<size_t>(robots);
  anchor_.assign(n, Vec2(NAN, NAN));
  anchor_time_.assign(n, 0.0);
  anchor_l_.assign(n, 0.0);
  open_.assign(n, -1);
  stalls_.clear();
  stalled_now_ = 0;
}

void StallWatch::observe(int i, const Vec2& p, double l, double t, double reach, double seconds) {
  const size_t k = static_cast<size_t>(i);
  if (!std::isfinite(anchor_[k].x()) || (p - anchor_[k]).norm() > reach) {
    // Progress: a new window starts here, and a stall in progress is over.
    if (open_[k] >= 0) {
      stalls_[static_cast<size_t>(open_[k])].until = t;
      open_[k] = -1;
      --stalled_now_;
    }
    anchor_[k] = p;
    anchor_time_[k] = t;
    anchor_l_[k] = l;
    return;
  }
  if (open_[k] < 0 && t - anchor_time_[k] >= seconds) {
    open_[k] = static_cast<long>(stalls_.size());
    stalls_.push_back({i, anchor_time_[k], NAN, anchor_[k], anchor_l_[k]});
    ++stalled_now_;
  }
}

void StallWatch::left(int i, double t) {
  const size_t k = static_cast<size_t>(i);
  if (open_[k] < 0) return;
  stalls_[static_cast<size_t>(open_[k])].until = t;
  open_[k] = -1;
  --stalled_now_;
}

std::string violations_csv(const std::vector<EnvelopeEvent>& events) {
  std::string out = "kind,level,robot,other,start,end,start_step,end_step,worst,bound,worst_t,x,y\n";
  for (const EnvelopeEvent& e : events) {
    out += std::string(to_string(e.kind)) + (e.breach() ? ",breach," : ",near_miss,");
    out += std::to_string(e.a) + ',' + (e.b >= 0 ? std::to_string(e.b) : "") + ',';
    append_number(out, e.start);
    out += ',';
    append_number(out, e.end);
    out += ',' + std::to_string(e.start_step) + ',' + std::to_string(e.end_step) + ',';
    for (double v : {e.worst, e.bound, e.worst_time, e.where.x()}) {
      append_number(out, v);
      out += ',';
    }
    append_number(out, e.where.y());
    out += '\n';
  }
  return out;
}

std::string stalls_csv(const std::vector<Stall>& stalls) {
  std::string out = "robot,since,until,x,y,l\n";
  for (const Stall& s : stalls) {
    out += std::to_string(s.robot) + ',';
    for (double v : {s.since, s.until, s.where.x(), s.where.y()}) {
      append_number(out, v);  // until: nan while still stalled
      out += ',';
    }
    append_number(out, s.l);
    out += '\n';
  }
  return out;
}

const char* to_string(EnvelopeKind kind) {
  switch (kind) {
    case EnvelopeKind::RobotRobot: return "robot_robot";
    case EnvelopeKind::SectionWall: return "section_wall";
    case EnvelopeKind::Wall: return "wall";
  }
  return "?";
}

}  // namespace tubeswarm
