#include "run/run.hpp"

#include <algorithm>
#include <stdexcept>

#include "base/interrupt.hpp"
#include "engine/simulation.hpp"
#include "run/metrics_rows.hpp"

namespace tubeswarm {

Take start_take(const Scene& scene, const std::string& label) {
  Take t;
  t.scene = &scene;
  t.label = label.empty() ? to_string(scene.controller.type) : label;
  t.state = initial_state(scene);
  return t;
}

bool StopOnSignal::keep_going(std::vector<Take>&) { return stop_signal == 0; }

namespace {

long last_step(const Take& t, long until_step) {
  const long total = t.scene->total_steps();
  return until_step < 0 ? total : std::min(until_step, total);
}

bool running(const Take& t, long until_step) {
  if (t.scene->simulation.until_all_exited && t.state.active.empty()) return false;  // the tube is empty
  return t.outcome == RunOutcome::Completed && t.state.step < last_step(t, until_step);
}

}  // namespace

void run(std::vector<Take>& takes, const std::vector<RunObserver*>& observers, long until_step) {
  for (const Take& t : takes)
    if (t.scene->simulation.dt != takes.front().scene->simulation.dt)
      throw std::invalid_argument("takes stepped side by side need one dt");
  for (RunObserver* o : observers) o->started(takes);
  auto any_running = [&] {
    return std::any_of(takes.begin(), takes.end(), [&](const Take& t) { return running(t, until_step); });
  };
  bool stop = false;
  while (!stop && any_running()) {
    for (RunObserver* o : observers)
      if (!o->keep_going(takes)) stop = true;
    if (stop) {
      for (Take& t : takes)
        if (running(t, until_step)) t.outcome = RunOutcome::Stopped;
      break;
    }
    for (Take& t : takes) {
      if (!running(t, until_step)) continue;
      steps_begun.fetch_add(1, std::memory_order_relaxed);
      in_step.store(true, std::memory_order_relaxed);
      step_overlapped(*t.scene, t.state);
      in_step.store(false, std::memory_order_relaxed);
      if (t.state.fault.raised) {
        t.outcome = RunOutcome::Fault;
        stop = true;
        break;
      }
    }
    if (std::any_of(observers.begin(), observers.end(), [&](const RunObserver* o) { return o->reads_measures(takes); }))
      for (Take& t : takes) settle(*t.scene, t.state);
    for (RunObserver* o : observers) o->stepped(takes);
    if (stop)  // a fault ends every take: the others stop where they are
      for (Take& t : takes)
        if (running(t, until_step)) t.outcome = RunOutcome::Stopped;
  }
  for (Take& t : takes) settle(*t.scene, t.state);
  for (RunObserver* o : observers) o->finished(takes);
}

RunOutcome run(const Scene& scene, State& state, const std::vector<RunObserver*>& observers, long until_step) {
  std::vector<Take> takes(1);
  takes[0].scene = &scene;
  takes[0].label = to_string(scene.controller.type);
  takes[0].state = std::move(state);
  MetricsRows rows(observers);
  std::vector<RunObserver*> all = {&rows};
  all.insert(all.end(), observers.begin(), observers.end());
  run(takes, all, until_step);
  state = std::move(takes[0].state);
  return takes[0].outcome;
}

}  // namespace tubeswarm
