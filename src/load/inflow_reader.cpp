#include "load/inflow_reader.hpp"

#include <algorithm>
#include <cmath>

#include "engine/robot_model.hpp"
#include "load/scene_values.hpp"
#include "load/tube_reader.hpp"

namespace tubeswarm::load {

namespace {

// rate: R, or schedule: [[from, rate], ...] with from increasing from 0.
void read_rate(YamlMap& m, InflowParams& in) {
  const std::optional<YamlValue> rate = m.get("rate"), schedule = m.get("schedule");
  if (rate && schedule) schedule->fail("give rate or schedule, not both");
  if (rate) {
    const double r = rate->at_least(0.0);
    if (r > kMaxInflowRate) rate->fail("expected at most " + fmt(kMaxInflowRate) + " robots/s, got " + rate->shown());
    in.schedule = {{0.0, r}};
  } else if (schedule) {
    const std::vector<YamlValue> rows = schedule->items(1);
    if (rows.size() > static_cast<size_t>(kMaxListEntries))
      schedule->fail("expected at most " + std::to_string(kMaxListEntries) + " rows");
    for (size_t k = 0; k < rows.size(); ++k) {
      const std::vector<YamlValue> pair = rows[k].items();
      if (pair.size() != 2) rows[k].fail("expected [from, rate]: a time in seconds and a rate in robots/s");
      const double from = pair[0].at_least(0.0), r = pair[1].at_least(0.0);
      if (r > kMaxInflowRate) pair[1].fail("expected at most " + fmt(kMaxInflowRate) + " robots/s, got " + pair[1].shown());
      if (k == 0 && from != 0.0) pair[0].fail("the schedule's first row starts at 0 s, got " + pair[0].shown());
      if (k > 0 && !(from > in.schedule.back().first))
        pair[0].fail("expected a time after the row before's " + fmt(in.schedule.back().first) + " s, got " + pair[0].shown());
      in.schedule.emplace_back(from, r);
    }
  }
  in.arrivals_on = rate || schedule;
  for (const auto& row : in.schedule) in.peak_rate = std::max(in.peak_rate, row.second);
}

// The slots of the spawn line C(at): lambda from the lower wall to the upper, `clearance` apart, each body
// at least the safety margin from both walls (Assumption 3 for every robot that enters).
std::vector<double> spawn_slots(const Scene& s, double at, double clearance) {
  // At least a hundredth of the body off each wall: with safety.margin 0 a body on the wall would touch it.
  const double rb = std::max(s.robots.safety_radius, s.robots.body_radius),
               margin = std::max(s.safety.margin, 0.01 * rb);
  const double lo = -s.tube.r_d(at).value + rb + margin, hi = s.tube.r_u(at).value - rb - margin;
  std::vector<double> slots;
  if (hi < lo) return slots;
  const long count = std::min(1L + static_cast<long>(std::floor((hi - lo) / clearance)), kMaxListEntries);
  const CurveFrame frame = s.tube.frame(at);
  for (long k = 0; k < count; ++k) {
    const double lambda = count == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(count - 1);
    // On a curved entrance the walls may come nearer than along C(at).
    if (s.walls.distance(frame.point + lambda * frame.normal) >= (rb + margin) * (1.0 - 1e-9)) slots.push_back(lambda);
  }
  return slots;
}

// Ids reserved for arrivals: every regular arrival, or the Poisson count's mean + 10 sd (the chance of more
// is below 1e-20; one beyond is refused and counted).
int reserve_for(const InflowParams& in, double duration) {
  const double end = std::min(in.until, duration);
  double mean = 0.0;
  for (size_t k = 0; k < in.schedule.size(); ++k) {
    const double from = in.schedule[k].first, to = k + 1 < in.schedule.size() ? in.schedule[k + 1].first : end;
    mean += in.schedule[k].second * std::max(0.0, std::min(to, end) - from);
  }
  const double reserve = in.arrivals == Arrivals::Regular ? std::floor(mean) + 1.0 : mean + 10.0 * std::sqrt(mean) + 10.0;
  return static_cast<int>(std::min(reserve, static_cast<double>(kMaxRobots) + 1.0));
}

}  // namespace

void read_inflow(const std::optional<YamlValue>& inflow, const std::optional<YamlValue>& recycle, Scene& s,
                 const SceneLimits& limits) {
  InflowParams& in = s.inflow;
  if (recycle) in.recycle = recycle->boolean();
  if (!inflow && !in.recycle) return;
  const YamlValue& at_v = inflow ? *inflow : *recycle;
  if (s.tube.closed())
    at_v.fail("a closed tube has neither entrance nor exit, so robots cannot arrive or be recycled: expected an open tube");
  if (s.simulation.until_all_exited)
    at_v.fail("with robots arriving the tube empties between arrivals: expected simulation.until: duration "
              "(the default) rather than all_exited");
  const double rb = std::max(s.robots.safety_radius, s.robots.body_radius);
  in.at = rb + s.safety.margin;
  in.clearance = 2.0 * rb + 2.0 * s.safety.margin;  // the larger of the safety disc and the body
  in.until = s.simulation.duration;
  std::optional<YamlValue> at_given, clearance_given;
  if (inflow) {
    YamlMap m(*inflow);
    read_rate(m, in);
    if (auto v = m.get("arrivals")) in.arrivals = v->choice({"regular", "poisson"}) == "regular" ? Arrivals::Regular : Arrivals::Poisson;
    if (auto v = m.get("until")) in.until = v->at_least(0.0);
    if (auto v = m.get("when_blocked"))
      in.when_blocked = v->choice({"defer", "refuse"}) == "defer" ? WhenBlocked::Defer : WhenBlocked::Refuse;
    if ((at_given = m.get("at"))) in.at = read_position(*at_given, s.tube.curve());  // l, or {x: ...}
    if ((clearance_given = m.get("spacing"))) {
      in.clearance = clearance_given->positive();
      if (in.clearance < 2.0 * rb)
        clearance_given->fail("expected at least the bodies' diameter " + fmt(2.0 * rb) +
                              " m (robots entering side by side would overlap), got " + clearance_given->shown());
    }
    m.finish();
    if (!in.arrivals_on && !in.recycle)
      inflow->fail("expected rate (robots/s) or schedule ([[from, rate], ...]) here, or robots.recycle: true");
  }
  // The whole body and the controlled point (a unicycle's lies ahead) before C(L), or it would enter exited.
  const double ahead = rb + (model_spec(s.robots.model).turns ? s.robots.lookahead : 0.0);
  if (in.at + ahead >= s.tube.length())
    (at_given ? *at_given : at_v)
        .fail("the spawn line at l = " + fmt(in.at) + " m leaves no room before the exit C(L) at " + fmt(s.tube.length()) +
              " m: a robot entering there reaches " + fmt(in.at + ahead) + " m: expected at below " +
              fmt(s.tube.length() - ahead) + " m");
  in.slots = spawn_slots(s, in.at, in.clearance);
  if (in.slots.empty())
    (at_given ? *at_given : at_v)
        .fail("the cross-section at l = " + fmt(in.at) + " m is too narrow for one robot of radius " + fmt(rb) +
              " m with the safety margin " + fmt(s.safety.margin) + " m from both walls: expected a wider entrance or another at");
  if (in.arrivals_on) {
    in.capacity = reserve_for(in, s.simulation.duration);
    if (static_cast<double>(in.capacity) + s.placed_count() > static_cast<double>(limits.max_robots))
      inflow->fail("the arrivals need " + std::to_string(in.capacity) + " robot ids, more than the " +
                   std::to_string(limits.max_robots) + " robots allowed: expected a lower rate or an earlier until");
  }
}

}  // namespace tubeswarm::load
