#include "metrics_rows.hpp"

#include <chrono>
#include <cmath>

#include "density.hpp"

namespace tubeswarm {

bool output_step(const Scene& scene, const State& state) {
  return state.step % scene.output.every == 0 || state.step == scene.total_steps();
}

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
  state.active_l(state.scratch_l);
  const OccupiedRegion region = occupied_region(scene.tube, state.scratch_l);
  const double h = scene.controller.h;
  state.density_grid.build(state.pos, state.active, 0.5 * kErrorCutoff * h);
  row.density_l2_error =
      density_l2_error(scene.tube, region, state.active, h, state.density_grid, state.threads, state.scratch_error);
  row.contacts_robot_robot = state.contacts_robot_robot;
  row.contacts_robot_wall = state.contacts_robot_wall;
  return row;
}

void MetricsRows::record(const Scene& scene, State& state) {
  // A step cut short by a fault gets no row: its outputs end at the last whole step.
  if (state.fault.raised || state.row_step == state.step || !output_step(scene, state)) return;
  const auto start = std::chrono::steady_clock::now();
  const MetricsRow row = metrics_row(scene, state);
  state.metrics_totals.add(row, scene.output.amd_window_start);
  state.rows.push_back(row);
  state.row_step = state.step;
  state.stage_seconds.metrics += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void MetricsRows::record(std::vector<Take>& takes) {
  for (Take& t : takes) record(*t.scene, t.state);
}

bool MetricsRows::reads_measures(const std::vector<Take>& takes) const {
  for (const Take& t : takes)
    if (!t.state.fault.raised && t.state.row_step != t.state.step && output_step(*t.scene, t.state)) return true;
  return false;
}

}  // namespace tubeswarm
