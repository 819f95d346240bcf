// The controller's safety envelope, watched every step independently of Box2D (docs/safety.md):
// intervals in which robots come within `margin` of it (d_ij < 2 r_s, d_t < r_s, Euclidean wall distance
// < r_s), and stalls, robots in the tube that stop making progress.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "base/geometry.hpp"

namespace tubeswarm {

enum class EnvelopeKind {
  RobotRobot,   // d_ij = |p_i - p_j| against 2 r_s
  SectionWall,  // d_t along C(l_i) against r_s, what the paper's u3 bounds
  Wall,         // the Euclidean distance to the wall polylines against r_s, what Box2D measures
};

inline constexpr EnvelopeKind kEnvelopeKinds[] = {EnvelopeKind::RobotRobot, EnvelopeKind::SectionWall, EnvelopeKind::Wall};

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

// Of every interval of one kind so far: how many were breaches and near misses, and the worst of them.
struct EnvelopeTotals {
  long breaches = 0, near_misses = 0;
  bool any = false;
  EnvelopeEvent worst;  // the smallest distance; of equal ones the first counted
  void add(const EnvelopeEvent& e);
};

// Intervals leave memory once closed (take_closed, for violations.csv as the run goes); the totals keep
// what the summary needs of them.
class SafetyWatch {
 public:
  // Called once per step for each robot or pair within the margin; `value` the distance, `bound` its limit.
  void observe(EnvelopeKind kind, int a, int b, double value, double bound, const Vec2& where, long step, double t);
  // Closes the intervals not observed in this step.
  void end_step(long step);
  // The intervals not yet taken: the closed ones in the order they closed, then the open ones in the order
  // they began.
  std::vector<EnvelopeEvent> events() const;
  // Takes the closed intervals out.
  std::vector<EnvelopeEvent> take_closed();
  size_t closed_count() const { return closed_.size(); }
  // Per kind, over every interval so far, the open ones included.
  EnvelopeTotals totals(EnvelopeKind kind) const;
  int open() const { return static_cast<int>(open_.size()); }

 private:
  std::vector<EnvelopeEvent> closed_;
  std::map<std::tuple<int, int, int>, EnvelopeEvent> open_;  // (kind, a, b) -> its interval, last seen this step
  EnvelopeTotals totals_[3];                                  // of the closed intervals, per kind
};

// Stalls leave memory once over (take_ended, for stalls.csv as the run goes); the count and the longest
// few stay for the summary.
class StallWatch {
 public:
  static constexpr size_t kLongest = 10;  // the longest stalls summary.json lists

  void reset(int robots);
  // Robot i is at p (curvilinear l) at time t; `reach` = stall_speed * stall_seconds.
  void observe(int i, const Vec2& p, double l, double t, double reach, double seconds);
  // Robot i left the tube: a stall it was in ends.
  void left(int i, double t);
  // The stalls not yet taken: those over in the order they ended, then those going on in robot order.
  std::vector<Stall> stalls() const;
  // Takes the stalls that are over out.
  std::vector<Stall> take_ended();
  size_t ended_count() const { return ended_.size(); }
  bool stalled(int i) const { return open_[static_cast<size_t>(i)].robot >= 0; }
  int stalled_now() const { return stalled_now_; }
  long count() const { return count_; }  // every stall so far
  // The kLongest longest stalls so far, those going on counted up to `now`; longest first.
  std::vector<Stall> longest(double now) const;

 private:
  void end(size_t k, double t);

  std::vector<Vec2> anchor_;
  std::vector<double> anchor_time_, anchor_l_;
  std::vector<Stall> open_;    // per robot: its stall going on (robot = -1: none)
  std::vector<Stall> ended_;   // over, not yet taken
  std::vector<Stall> longest_; // the kLongest longest that are over, longest first
  long count_ = 0;
  int stalled_now_ = 0;
};

const char* to_string(EnvelopeKind kind);

}  // namespace tubeswarm
