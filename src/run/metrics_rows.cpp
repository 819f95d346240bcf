#include "run/metrics_rows.hpp"

#include <algorithm>
#include <cmath>

#include "base/stopwatch.hpp"
#include "engine/density.hpp"
#include "engine/sections.hpp"
#include "engine/simulation.hpp"

namespace tubeswarm {

bool output_step(const Scene& scene, const State& state) {
  return state.step % scene.output.every == 0 || state.step == scene.total_steps() ||
         (scene.simulation.until_all_exited && state.active.empty());  // the run's last step
}

namespace {

// The estimates of the last control stage against the centralized values it computed from the same
// positions (estimate_density): state.occupied and state.rho_hat, for the robots the controller saw.
void estimate_errors(const State& state, MetricsRow& row) {
  row.estimates = true;
  if (state.estimate_step < 0 || state.control_in.empty()) return;  // t = 0: no control yet
  double lb_sum = 0, lb_max = 0, lf_sum = 0, lf_max = 0, rho_sum = 0, rho_max = 0, n_sum = 0;
  double n_min = INFINITY, n_max = -INFINITY;
  for (const api::RobotInput& in : state.control_in) {  // in index order
    const api::Estimate& e = state.estimate[in.id];
    const double lb = std::abs(e.l_b - state.occupied.l_b), lf = std::abs(e.l_f - state.occupied.l_f);
    const double rho = std::abs(e.rho_hat - state.rho_hat[in.id]);
    lb_sum += lb;
    lf_sum += lf;
    rho_sum += rho;
    n_sum += e.n;
    lb_max = std::max(lb_max, lb);
    lf_max = std::max(lf_max, lf);
    rho_max = std::max(rho_max, rho);
    n_min = std::min(n_min, e.n);
    n_max = std::max(n_max, e.n);
  }
  const double n = static_cast<double>(state.control_in.size());
  row.l_b_error_mean = lb_sum / n;
  row.l_b_error_max = lb_max;
  row.l_f_error_mean = lf_sum / n;
  row.l_f_error_max = lf_max;
  row.rho_hat_error_mean = rho_sum / n;
  row.rho_hat_error_max = rho_max;
  row.n_estimate_mean = n_sum / n;
  row.n_estimate_min = n_min;
  row.n_estimate_max = n_max;
  row.graph_components = state.graph_components;
  row.n_true = n;
}

}  // namespace

MetricsRow metrics_row(const Scene& scene, State& state) {
  const State::Distances& d = state.distances;
  const size_t n = state.active.size();
  MetricsRow row;
  row.t = state.time;
  row.in_tube = static_cast<int>(n);
  row.exited = state.exited();
  row.amd = n > 1 ? d.nearest_sum / static_cast<double>(n) : NAN;
  row.min_robot_distance = n > 1 ? d.nearest_min : NAN;
  row.min_wall_distance = n > 0 ? d.wall_min : NAN;
  const OccupiedRegion& region = occupied_now(scene, state);
  const double h = scene.controller.h;
  state.density_grid.build(state.pos, state.active, 0.5 * kErrorCutoff * h);
  // Undefined with the tube empty (no rho_d to compare with), as AMD is: NaN, never a 0 that averages in.
  row.density_l2_error =
      n == 0 ? NAN
             : density_l2_error(scene.tube, region, state.active, h, state.density_grid, state.threads, state.scratch_error);
  row.contacts_robot_robot = state.contacts_robot_robot;
  row.contacts_robot_wall = state.contacts_robot_wall;
  const double window = scene.output.exit_rate_window, from = state.time - window;
  long recent = 0;
  for (auto t = state.exits.rbegin(); t != state.exits.rend() && *t > from; ++t) ++recent;  // in time order
  row.exit_rate = static_cast<double>(recent) / window;
  row.inflow = scene.inflow.on();
  row.waiting = static_cast<long>(state.inflow.queue.size());
  row.entered = state.inflow.totals.entered;
  row.sections = measure_sections(scene, state);
  row.filtered = state.filter_since_row.robot_steps;
  row.filter_change_max = state.filter_since_row.max_change;
  row.filter_infeasible = state.filter_since_row.infeasible;
  if (state.controller_needs.estimates) estimate_errors(state, row);
  return row;
}

std::optional<MetricsRow> MetricsRows::record(const Scene& scene, State& state) {
  // A step cut short by a fault gets no row: its outputs end at the last whole step.
  if (state.fault.raised || state.row_step == state.step || !output_step(scene, state)) return std::nullopt;
  const Clock::time_point start = Clock::now();
  const MetricsRow row = metrics_row(scene, state);
  state.metrics_totals.add(row, scene.output.amd_window_start, scene.output.measure_from);
  state.row_step = state.step;
  state.filter_since_row = {};
  state.stage_seconds.metrics += seconds_since(start);
  return row;
}

void MetricsRows::record(std::vector<Take>& takes) {
  for (size_t k = 0; k < takes.size(); ++k)
    if (const std::optional<MetricsRow> row = record(*takes[k].scene, takes[k].state))
      for (RunObserver* sink : sinks_) sink->recorded(k, *row);
}

bool MetricsRows::reads_measures(const std::vector<Take>& takes) const {
  for (const Take& t : takes)
    if (!t.state.fault.raised && t.state.row_step != t.state.step && output_step(*t.scene, t.state)) return true;
  return false;
}

}  // namespace tubeswarm
