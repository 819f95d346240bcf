#include "engine/safety.hpp"

#include <algorithm>

#include "engine/metrics.hpp"

namespace tubeswarm {

void EnvelopeTotals::add(const EnvelopeEvent& e) {
  (e.breach() ? breaches : near_misses)++;
  if (!any || e.worst < worst.worst) worst = e;
  any = true;
}

void SafetyWatch::observe(EnvelopeKind kind, int a, int b, double value, double bound, const Vec2& where, long step,
                          double t) {
  const auto key = std::make_tuple(static_cast<int>(kind), a, b);
  const auto it = open_.find(key);
  if (it == open_.end()) {
    open_.emplace(key, EnvelopeEvent{kind, a, b, step, step, t, t, value, bound, where, t});
    return;
  }
  EnvelopeEvent& e = it->second;
  e.end_step = step;
  e.end = t;
  if (value < e.worst) {
    e.worst = value;
    e.where = where;
    e.worst_time = t;
  }
}

void SafetyWatch::end_step(long step) {
  std::erase_if(open_, [&](const auto& entry) {
    const EnvelopeEvent& e = entry.second;
    if (e.end_step >= step) return false;
    totals_[static_cast<int>(e.kind)].add(e);
    closed_.push_back(e);
    return true;
  });
}

std::vector<EnvelopeEvent> SafetyWatch::events() const {
  std::vector<EnvelopeEvent> all = closed_;
  const size_t first_open = all.size();
  for (const auto& entry : open_) all.push_back(entry.second);
  std::stable_sort(all.begin() + static_cast<long>(first_open), all.end(),
                   [](const EnvelopeEvent& x, const EnvelopeEvent& y) { return x.start_step < y.start_step; });
  return all;
}

std::vector<EnvelopeEvent> SafetyWatch::take_closed() {
  std::vector<EnvelopeEvent> out;
  out.swap(closed_);
  return out;
}

EnvelopeTotals SafetyWatch::totals(EnvelopeKind kind) const {
  EnvelopeTotals t = totals_[static_cast<int>(kind)];
  for (const auto& entry : open_)
    if (entry.second.kind == kind) t.add(entry.second);
  return t;
}

void StallWatch::reset(int robots) {
  const size_t n = static_cast<size_t>(robots);
  anchor_.assign(n, Vec2(NAN, NAN));
  anchor_time_.assign(n, 0.0);
  anchor_l_.assign(n, 0.0);
  open_.assign(n, Stall{});
  ended_.clear();
  longest_.clear();
  count_ = 0;
  stalled_now_ = 0;
}

namespace {

// Inserts s into `longest` (longest first, at most `most`; a stall going on counts up to `now`); of equal
// lengths the earlier first, then the lower robot index.
void keep_longest(std::vector<Stall>& longest, const Stall& s, double now, size_t most) {
  auto length = [&](const Stall& x) { return (std::isnan(x.until) ? now : x.until) - x.since; };
  auto before = [&](const Stall& x, const Stall& y) {
    if (length(x) != length(y)) return length(x) > length(y);
    return x.since != y.since ? x.since < y.since : x.robot < y.robot;
  };
  const auto at = std::lower_bound(longest.begin(), longest.end(), s, before);
  if (static_cast<size_t>(at - longest.begin()) >= most) return;
  longest.insert(at, s);
  if (longest.size() > most) longest.pop_back();
}

}  // namespace

void StallWatch::end(size_t k, double t) {
  Stall& s = open_[k];
  s.until = t;
  ended_.push_back(s);
  keep_longest(longest_, s, t, kLongest);
  s = Stall{};
  --stalled_now_;
}

void StallWatch::observe(int i, const Vec2& p, double l, double t, double reach, double seconds) {
  const size_t k = static_cast<size_t>(i);
  if (!std::isfinite(anchor_[k].x()) || (p - anchor_[k]).norm() > reach) {
    // Progress: a new window starts here, and a stall in progress is over.
    if (open_[k].robot >= 0) end(k, t);
    anchor_[k] = p;
    anchor_time_[k] = t;
    anchor_l_[k] = l;
    return;
  }
  if (open_[k].robot < 0 && t - anchor_time_[k] >= seconds) {
    open_[k] = {i, anchor_time_[k], NAN, anchor_[k], anchor_l_[k]};
    ++count_;
    ++stalled_now_;
  }
}

void StallWatch::left(int i, double t) {
  const size_t k = static_cast<size_t>(i);
  if (open_[k].robot >= 0) end(k, t);
  anchor_[k] = Vec2(NAN, NAN);  // a recycled robot's window starts afresh where it enters
}

std::vector<Stall> StallWatch::stalls() const {
  std::vector<Stall> all = ended_;
  for (const Stall& s : open_)
    if (s.robot >= 0) all.push_back(s);
  return all;
}

std::vector<Stall> StallWatch::take_ended() {
  std::vector<Stall> out;
  out.swap(ended_);
  return out;
}

std::vector<Stall> StallWatch::longest(double now) const {
  std::vector<Stall> out = longest_;
  for (const Stall& s : open_)
    if (s.robot >= 0) keep_longest(out, s, now, kLongest);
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
