// The metrics rows of a run (model.md section 7; metrics.csv): at t = 0, every output.every steps and at the
// last step, an observer of the run loop records one row of the state as it then is.
#pragma once

#include "observer.hpp"

namespace tubeswarm {

// Is this step one that gets a metrics row?
bool output_step(const Scene& scene, const State& state);

// The state's row now: in-tube and exited counts, AMD and the minima of this step's distances, the density
// error ||rho_hat - rho_d||_2 over R_O, and the contacts so far. Needs the step's measures settled.
MetricsRow metrics_row(const Scene& scene, State& state);

// Appends metrics_row() to state.rows (and its totals) on output steps, at most once per step.
class MetricsRows : public RunObserver {
 public:
  void started(std::vector<Take>& takes) override { record(takes); }
  bool reads_measures(const std::vector<Take>& takes) const override;
  void stepped(std::vector<Take>& takes) override { record(takes); }

  static void record(const Scene& scene, State& state);

 private:
  static void record(std::vector<Take>& takes);
};

}  // namespace tubeswarm
