#include "engine/inflow.hpp"

#include <algorithm>
#include <cmath>

#include "base/splitmix.hpp"
#include "engine/robot_model.hpp"
#include "engine/safety_filter.hpp"
#include "engine/scene.hpp"
#include "engine/state.hpp"

namespace tubeswarm {

namespace {

constexpr std::uint64_t kInflowStream = 0x6a09e667f3bcc909ULL;  // keeps the arrivals' draws apart from others

// A uniform number in (0, 1) from the counter-based stream: the same arrivals for a seed, whatever else draws.
double uniform_draw(const Scene& scene, InflowState& in) {
  const std::uint64_t bits = splitmix64(scene.simulation.seed ^ kInflowStream ^ splitmix64(in.draws++));
  return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53;
}

// The arrivals in (t - dt, t].
int arrivals_in_step(const Scene& scene, InflowState& in, double t) {
  const InflowParams& p = scene.inflow;
  if (!p.arrivals_on) return 0;
  if (p.arrivals == Arrivals::Regular) {
    in.owed += p.rate_integral(t - scene.simulation.dt, t);  // exact across schedule rows and until
    const int due = static_cast<int>(std::floor(in.owed + 1e-9));
    in.owed -= due;
    return due;
  }
  // Poisson: exponential gaps at the peak rate, each candidate kept with rate(t) / peak (thinning).
  if (p.peak_rate <= 0.0) return 0;
  int due = 0;
  for (; in.next_candidate <= t; in.next_candidate += -std::log(uniform_draw(scene, in)) / p.peak_rate)
    if (uniform_draw(scene, in) * p.peak_rate < p.rate_at(in.next_candidate)) ++due;
  return due;
}

Vec2 slot_point(const Scene& scene, size_t slot) {
  const CurveFrame frame = scene.tube.frame(scene.inflow.at);
  return frame.point + scene.inflow.slots[slot] * frame.normal;
}

// The first free slot from next_slot on, or -1: free when every body in the tube is `clearance` away, and
// for a model that cannot stop at once (the double integrator) further by its braking distance towards it.
long free_slot(const Scene& scene, const State& state, size_t from) {
  const size_t count = scene.inflow.slots.size();
  const double clearance = scene.inflow.clearance;
  const bool inertial = model_spec(scene.robots.model).inertial;
  for (size_t k = 0; k < count; ++k) {
    const size_t slot = (from + k) % count;
    const Vec2 q = slot_point(scene, slot);
    bool free = true;
    for (int j : state.active) {
      const Vec2 to_slot = q - state.centre.col(j);
      const double d = to_slot.norm();
      double need = clearance;
      if (inertial && d > 0.0)
        need += braking_distance(to_slot.dot(state.body_velocity.col(j)) / d, scene.robots.max_acceleration);
      if (d < need) {
        free = false;
        break;
      }
    }
    if (free) return static_cast<long>(slot);
  }
  return -1;
}

// Robot i enters at rest with its centre on the slot, turned along the curve (a unicycle).
void enter(const Scene& scene, State& state, int i, size_t slot) {
  const Vec2 centre = slot_point(scene, slot);
  const CurveFrame frame = scene.tube.frame(scene.inflow.at);
  const bool turns = model_spec(scene.robots.model).turns;
  state.heading[i] = turns ? std::atan2(frame.tangent.y(), frame.tangent.x()) : 0.0;
  state.centre.col(i) = centre;
  state.pos.col(i) = turns ? controlled_point(scene.robots, centre, state.heading[i]) : centre;
  const TubeLocation loc = scene.tube.locate(state.pos.col(i), scene.inflow.at);
  state.coord[i] = loc.q;
  state.frame[i] = loc.frame;
  state.vel.col(i).setZero();
  state.body_velocity.col(i).setZero();
  state.turn_rate[i] = 0.0;
  for (Eigen::Matrix2Xd* term : {&state.u1, &state.u2, &state.u3, &state.u123, &state.u4}) term->col(i).setZero();
  state.rho_hat[i] = state.rho_d[i] = 0.0;
  state.estimate[i] = api::Estimate{NAN, NAN, NAN, NAN};
  state.in_tube[static_cast<size_t>(i)] = 1;
  state.inflow.waiting[static_cast<size_t>(i)] = 0;
  state.section_counts.enter(i, loc.q.l);
  state.perturbation.enter(scene.robots, i, state.pos.col(i));
  state.physics->add(i, centre, state.heading[i]);
  state.active.insert(std::upper_bound(state.active.begin(), state.active.end(), i), i);
  state.inflow.entered.push_back(i);
}

// The robot (or, for a new arrival, the next reserved id) enters on the slot; `since` is when it arrived.
void seat(const Scene& scene, State& state, int robot, long slot, double since) {
  InflowState& in = state.inflow;
  const bool arrival = robot < 0;
  if (arrival) robot = in.next_id++;
  enter(scene, state, robot, static_cast<size_t>(slot));
  in.next_slot = static_cast<size_t>(slot + 1) % scene.inflow.slots.size();
  ++in.totals.entered;
  in.totals.deferred += arrival && state.time - since > 0.5 * scene.simulation.dt;  // arrivals that waited
  in.totals.wait_sum += state.time - since;
}

// The queue enters, in order, while slots are free.
void admit_queue(const Scene& scene, State& state) {
  InflowState& in = state.inflow;
  while (!in.queue.empty()) {
    const long slot = free_slot(scene, state, in.next_slot);
    if (slot < 0) return;  // every slot taken: the rest wait
    const InflowState::Waiting w = in.queue.front();
    in.queue.pop_front();
    if (w.robot < 0) --in.queued_new;
    seat(scene, state, w.robot, slot, w.since);
  }
}

}  // namespace

void start_inflow(const Scene& scene, State& state) {
  InflowState& in = state.inflow;
  in.on = scene.inflow.on();
  const size_t n = static_cast<size_t>(scene.robot_count());
  in.laps.assign(n, 0);
  in.waiting.assign(n, 0);
  for (size_t i = static_cast<size_t>(scene.placed_count()); i < n; ++i) in.waiting[i] = 1;
  in.next_id = scene.placed_count();
  const double peak = scene.inflow.peak_rate;
  if (scene.inflow.arrivals == Arrivals::Poisson && peak > 0.0) in.next_candidate = -std::log(uniform_draw(scene, in)) / peak;
}

void recycle_robot(State& state, int robot) {
  InflowState& in = state.inflow;
  ++in.totals.recycled;
  in.waiting[static_cast<size_t>(robot)] = 1;
  in.queue.push_back({robot, state.time});
  in.totals.queue_max = std::max(in.totals.queue_max, in.queue.size());
}

void admit_arrivals(const Scene& scene, State& state) {
  if (!scene.inflow.on()) return;
  InflowState& in = state.inflow;
  in.entered.clear();
  admit_queue(scene, state);  // those already waiting (deferred, or recycled) go first
  const int due = arrivals_in_step(scene, in, state.time);
  for (int k = 0; k < due; ++k) {
    if (in.next_id + in.queued_new >= scene.robot_count()) {  // beyond the reserved ids (Poisson only)
      ++in.totals.refused;
      continue;
    }
    if (scene.inflow.when_blocked == WhenBlocked::Refuse) {  // a seat now, behind no one, or never
      const long slot = in.queue.empty() ? free_slot(scene, state, in.next_slot) : -1;
      if (slot < 0) {
        ++in.totals.refused;
        continue;
      }
      ++in.totals.arrivals;
      seat(scene, state, -1, slot, state.time);
      continue;
    }
    ++in.totals.arrivals;
    ++in.queued_new;
    in.queue.push_back({-1, state.time});
    admit_queue(scene, state);
  }
  in.totals.queue_max = std::max(in.totals.queue_max, in.queue.size());
}

}  // namespace tubeswarm
