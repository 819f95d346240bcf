#include "run/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include "base/stopwatch.hpp"
#include "engine/robot_model.hpp"
#include "engine/simulation.hpp"
#include "run/run.hpp"

namespace tubeswarm {

namespace {

long peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss * 1024L;  // Linux reports kilobytes
}

}  // namespace

void CommandLog::start(const State& state) { headings_ = state.heading; }

void CommandLog::record(const Scene& scene, const State& state) {
  Step step;
  step.motions.reserve(state.active.size());
  entered_now_.assign(static_cast<size_t>(scene.robot_count()), 0);
  for (int i : state.inflow.entered) entered_now_[static_cast<size_t>(i)] = 1;
  auto motion = [&](int i) {
    step.motions.push_back({i, static_cast<float>(state.body_velocity(0, i)), static_cast<float>(state.body_velocity(1, i)),
                            static_cast<float>(state.turn_rate[i])});
  };
  // In the world during this step: in the tube now but for those that entered at its end, and those that left
  // at its end (a recycled robot may do both, in that order, as the step did).
  for (int i = 0; i < scene.robot_count(); ++i) {
    const bool left_now = state.exit_time[i] == state.time;
    const bool in_tube = state.in_tube[static_cast<size_t>(i)] && !entered_now_[static_cast<size_t>(i)];
    if (left_now || in_tube) motion(i);
    if (left_now) step.leaving.push_back(i);
  }
  for (int i : state.inflow.entered) step.entering.push_back({i, state.centre.col(i), state.heading[i]});
  steps_.push_back(std::move(step));
}

double CommandLog::replay(const Scene& scene) const {
  PhysicsWorld world(scene, headings_, model_spec(scene.robots.model).turns);
  const SimulationParams& sim = scene.simulation;
  const auto start = Clock::now();
  for (const Step& step : steps_) {
    for (const Motion& m : step.motions) world.drive(m.robot, {Vec2(m.vx, m.vy), m.turn_rate});
    world.step(sim.dt, sim.velocity_iterations, sim.position_iterations);
    world.clear_contacts();
    for (int i : step.leaving) world.remove(i);
    for (const Entry& e : step.entering) world.add(e.robot, e.centre, e.heading);
  }
  return seconds_since(start);
}

double bench_memory_bytes(const Scene& scene, long steps) {
  if (steps <= 0) steps = scene.total_steps();
  return static_cast<double>(steps) * (static_cast<double>(scene.robot_count()) * sizeof(CommandLog::Motion) + 64.0);
}

namespace {

// Bench's own observer: counts the robot-steps, logs each step's body motions for the replay (its own time
// kept apart from the run's) and drops what a run would have written, so that memory stays the state's.
class BenchLog : public RunObserver {
 public:
  void stepped(std::vector<Take>& takes) override {
    const auto start = Clock::now();
    State& state = takes.front().state;
    robot_steps += static_cast<double>(active_before);
    active_before = state.active.size();
    if (!state.fault.raised) log.record(*takes.front().scene, state);
    // Nothing is written, only the timings matter: the events a run's files would take are dropped.
    state.contact_events.clear();
    if (state.envelope.closed_count() > 0) state.envelope.take_closed();
    if (state.stalls.ended_count() > 0) state.stalls.take_ended();
    own_seconds += seconds_since(start);
  }
  void started(std::vector<Take>& takes) override {
    active_before = takes.front().state.active.size();
    log.start(takes.front().state);
  }

  CommandLog log;
  double robot_steps = 0.0;
  double own_seconds = 0.0;
  size_t active_before = 0;
};

}  // namespace

BenchResult bench_scene(const Scene& scene, long steps, const std::vector<RunObserver*>& observers) {
  if (steps <= 0) steps = scene.total_steps();
  BenchResult r;
  r.robots = scene.robot_count();
  auto start = Clock::now();
  State state = initial_state(scene);
  r.setup_seconds = seconds_since(start);
  r.threads = state.threads;

  BenchLog bench;
  std::vector<RunObserver*> all = observers;
  all.push_back(&bench);
  start = Clock::now();
  const RunOutcome outcome = run(scene, state, all, steps);  // as `tubeswarm run` runs, rows included
  r.wall_seconds = seconds_since(start) - bench.own_seconds;
  r.fault = outcome == RunOutcome::Fault;
  r.steps = state.step;
  r.robot_steps = bench.robot_steps;
  r.peak_rss_bytes = peak_rss_bytes();
  r.exited = state.exited();
  r.contacts_robot_robot = state.contacts_robot_robot;
  r.contacts_robot_wall = state.contacts_robot_wall;
  const State::StageSeconds& t = state.stage_seconds;
  r.projection = t.projection;
  r.density = t.density;
  r.control = t.control;
  r.filter = t.filter;
  r.physics = t.physics;
  r.contacts = t.contacts;
  r.metrics = t.metrics;
  r.safety = t.safety;
  state = State();  // free the run's world before the replay builds its own

  r.box2d_only_seconds = bench.log.replay(scene);
  return r;
}

namespace {

struct Spread {
  double median, min, max;
};

Spread spread(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return {n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v.front(), v.back()};
}

nlohmann::ordered_json to_json(const Spread& s) { return {{"median", s.median}, {"min", s.min}, {"max", s.max}}; }

}  // namespace

std::string to_json(const Scene& scene, const std::vector<BenchResult>& runs) {
  std::vector<double> wall, box2d, ratio;
  for (const BenchResult& run : runs) {
    wall.push_back(run.wall_seconds);
    box2d.push_back(run.box2d_only_seconds);
    ratio.push_back(run.box2d_only_seconds > 0.0 ? run.wall_seconds / run.box2d_only_seconds : 0.0);
  }
  std::vector<size_t> order(runs.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return wall[a] < wall[b]; });
  const BenchResult& r = runs[order[(order.size() - 1) / 2]];  // the median run (the lower of two middles)
  nlohmann::ordered_json j;
  j["scene"] = scene.name;
  j["controller"] = to_string(scene.controller.type);
  j["kde_method"] = to_string(scene.controller.kde_method);
  j["kde_cutoff"] = scene.controller.kde_cutoff;
  j["robots"] = r.robots;
  j["steps"] = r.steps;
  j["threads"] = r.threads;
  j["setup_seconds"] = r.setup_seconds;
  j["wall_seconds"] = r.wall_seconds;
  j["robot_steps_per_second"] = r.wall_seconds > 0.0 ? r.robot_steps / r.wall_seconds : 0.0;
  j["step_milliseconds"] = 1e3 * r.wall_seconds / static_cast<double>(r.steps);
  j["stage_seconds"] = {{"projection", r.projection}, {"density", r.density}, {"control", r.control}, {"filter", r.filter},
                        {"physics", r.physics},       {"contacts", r.contacts}, {"metrics", r.metrics},
                        {"safety", r.safety}};
  j["box2d_only_seconds"] = r.box2d_only_seconds;
  j["step_over_box2d"] = r.box2d_only_seconds > 0.0 ? r.wall_seconds / r.box2d_only_seconds : 0.0;
  j["repeats"] = runs.size();
  j["spread"] = {{"wall_seconds", to_json(spread(wall))},
                 {"box2d_only_seconds", to_json(spread(box2d))},
                 {"step_over_box2d", to_json(spread(ratio))}};
  j["peak_rss_bytes"] = r.peak_rss_bytes;
  j["peak_rss_bytes_per_robot"] = r.robots > 0 ? r.peak_rss_bytes / r.robots : 0;
  j["exited"] = r.exited;
  j["contacts"] = {{"robot_robot", r.contacts_robot_robot}, {"robot_wall", r.contacts_robot_wall}};
  return j.dump();
}

}  // namespace tubeswarm
