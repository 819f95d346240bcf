// The run loop: the one loop that `run`, `render`, `compare` and `bench` drive (docs/architecture.md). It steps one or
// more takes side by side until each reaches its duration, a stop or a fault; the step computes, observers
// record: metrics rows (metrics_rows.hpp), output files (output.hpp), frames (render/recording.hpp),
// progress lines and stops.
#pragma once

#include <string>
#include <vector>

#include "engine/scene.hpp"
#include "engine/state.hpp"
#include "run/observer.hpp"

namespace tubeswarm {

// A take of `scene` at t = 0, labelled with its controller unless a label is given.
Take start_take(const Scene& scene, const std::string& label = "");

// Stops the run at the first SIGINT, SIGTERM or SIGHUP (interrupt.hpp).
class StopOnSignal : public RunObserver {
 public:
  bool keep_going(std::vector<Take>& takes) override;
};

// Steps the takes, one step of each per round, until every take has reached `until_step` (its total steps
// if negative or beyond them), an observer stops them, or one faults (then all stop: the others Stopped).
// The takes must share dt, so that a round is one instant for all. The outcomes are in the takes.
void run(std::vector<Take>& takes, const std::vector<RunObserver*>& observers, long until_step = -1);

// One scene's run from `state`, with the metrics rows recorded (MetricsRows) before the other observers.
RunOutcome run(const Scene& scene, State& state, const std::vector<RunObserver*>& observers = {},
               long until_step = -1);

}  // namespace tubeswarm
