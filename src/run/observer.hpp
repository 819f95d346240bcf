// What the run loop (run.hpp) steps and who watches it: takes, their outcomes, and the observer interface
// through which metrics rows, output files, frames, progress and stops see the run.
#pragma once

#include <string>
#include <vector>

#include "engine/scene.hpp"
#include "engine/state.hpp"

namespace tubeswarm {

enum class RunOutcome {
  Completed,  // the duration (or the step asked for) was reached
  Stopped,    // an observer said stop (an interrupt), or another take faulted
  Fault,      // a robot's state became non-finite: state.fault says where
};

// One run of one scene: `compare` has two (one per controller), stepped in lockstep.
struct Take {
  const Scene* scene = nullptr;
  std::string label;  // its name in frames and folders: the controller's, by default
  State state;
  RunOutcome outcome = RunOutcome::Completed;
};

// What watches a run. Every call sees all takes; a take that has finished is not stepped again.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // Once, before the first step of this run (the takes as they are: t = 0 for a new take).
  virtual void started(std::vector<Take>& /*takes*/) {}
  // Before each round of steps, the first included: false stops every take (RunOutcome::Stopped).
  virtual bool keep_going(std::vector<Take>& /*takes*/) { return true; }
  // Will stepped() read what this round's step measures (distances, minima, the safety watch)? If any
  // observer will, the loop settles the measures first; otherwise they may still be pending, being computed
  // beside the next Box2D step (step_overlapped).
  virtual bool reads_measures(const std::vector<Take>& /*takes*/) const { return false; }
  // After each round: every take still running has advanced one step.
  virtual void stepped(std::vector<Take>& /*takes*/) {}
  // A metrics row of take `take` as it is recorded (metrics_rows.hpp: at t = 0, every output.every steps
  // and at the last step): rows reach the files, the trajectories and the tests only this way.
  virtual void recorded(size_t /*take*/, const MetricsRow& /*row*/) {}
  // Once at the end: every take settled, its outcome set.
  virtual void finished(std::vector<Take>& /*takes*/) {}
};

}  // namespace tubeswarm
