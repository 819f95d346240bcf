// The metrics rows of a run (model.md section 7; metrics.csv): at t = 0, every output.every steps and at the
// last step, an observer of the run loop records one row of the state as it then is.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "run/observer.hpp"

namespace tubeswarm {

// Is this step one that gets a metrics row?
bool output_step(const Scene& scene, const State& state);

// The state's row now: in-tube and exited counts, AMD and the minima of this step's distances, the density
// error ||rho_hat - rho_d||_2 over R_O, and the contacts so far. Needs the step's measures settled.
MetricsRow metrics_row(const Scene& scene, State& state);

// Records metrics_row() on output steps, at most once per step: adds it to the state's totals (summary.json)
// and hands it to each of `sinks` (RunObserver::recorded), which the run loop puts first.
class MetricsRows : public RunObserver {
 public:
  explicit MetricsRows(std::vector<RunObserver*> sinks = {}) : sinks_(std::move(sinks)) {}
  void started(std::vector<Take>& takes) override { record(takes); }
  bool reads_measures(const std::vector<Take>& takes) const override;
  void stepped(std::vector<Take>& takes) override { record(takes); }

  // The row of this step, if it is an output step whose row is not recorded yet; added to the totals.
  static std::optional<MetricsRow> record(const Scene& scene, State& state);

 private:
  void record(std::vector<Take>& takes);
  std::vector<RunObserver*> sinks_;
};

}  // namespace tubeswarm
