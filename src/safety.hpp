// The controller's safety envelope, watched every step independently of Box2D (docs/safety.md):
// intervals in which robots come within `margin` of it (d_ij < 2 r_s, d_t < r_s, Euclidean wall distance
// < r_s), and stalls, robots in the tube that stop making progress.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "geometry.hpp"

namespace tubeswarm {

enum class EnvelopeKind {
  RobotRobot,   // d_ij = |p_i - p_j| against 2 r_s
  SectionWall,  // d_t along C(l_i) against r_s, what the paper's u3 bounds
  Wall,         // the Euclidean distance to the wall polylines against r_s, what Box2D measures
};

// One interval of steps in which a robot (or pair) was within the margin of one bound of the envelope.
struct EnvelopeEvent {
  EnvelopeKind kind = EnvelopeKind::RobotRobot;
  int a = -1, b = -1;             // robots (b = -1 for the walls)
  long start_step = 0, end_step = 0;
  double start = 0.0, end = 0.0;  // [s] first and last step of the interval
  double worst = 0.0;             // [m] smallest distance in it
  double bound = 0.0;             // [m] 2 r_s or r_s
  Vec2 where = Vec2::Zero();      // [m] robot a's centre (the pair's midpoint) at the worst
  double worst_time = 0.0;        // [s]
  bool breach() const { return worst < bound; }  // otherwise a near miss
};

// A robot in the tube whose net displacement stayed under stall_speed * stall_seconds for stall_seconds.
struct Stall {
  int robot = -1;
  double since = 0.0;         // [s] start of the window in which it stopped making progress
  double until = NAN;         // [s] when it moved on again; NaN while it is still stalled
  Vec2 where = Vec2::Zero();  // [m] where it stalled
  double l = 0.0;             // [m] its l there
};

class SafetyWatch {
 public:
  // Called once per step for each robot or pair within the margin; `value` the distance, `bound` its limit.
  void observe(EnvelopeKind kind, int a, int b, double value, double bound, const Vec2& where, long step, double t);
  // Closes the intervals not observed in this step.
  void end_step(long step);
  const std::vector<EnvelopeEvent>& events() const { return events_; }
  int open() const { return static_cast<int>(open_.size()); }

 private:
  std::vector<EnvelopeEvent> events_;
  std::map<std::tuple<int, int, int>, size_t> open_;  // (kind, a, b) -> index in events_, last seen this step
};

class StallWatch {
 public:
  void reset(int robots);
  // Robot i is at p (curvilinear l) at time t; `reach` = stall_speed * stall_seconds.
  void observe(int i, const Vec2& p, double l, double t, double reach, double seconds);
  // Robot i left the tube: a stall it was in ends.
  void left(int i, double t);
  const std::vector<Stall>& stalls() const { return stalls_; }
  bool stalled(int i) const { return open_[static_cast<size_t>(i)] >= 0; }
  int stalled_now() const { return stalled_now_; }

 private:
  std::vector<Vec2> anchor_;
  std::vector<double> anchor_time_, anchor_l_;
  std::vector<long> open_;  // index into stalls_, or -1
  std::vector<Stall> stalls_;
  int stalled_now_ = 0;
};

const char* to_string(EnvelopeKind kind);

// stalls.csv as text: a header, then one line per stall in the order they were detected.
std::string stalls_csv(const std::vector<Stall>& stalls);

// violations.csv as text: a header, then one line per interval in the order they began.
std::string violations_csv(const std::vector<EnvelopeEvent>& events);

}  // namespace tubeswarm
