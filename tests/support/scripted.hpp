// A step of the simulation with the controller's stages replaced by a script: `command` sets the velocities,
// then Box2D steps and every recording stage runs as in step(); a metrics row it records goes to `rows`.
// For tests that need robots to collide.
#pragma once

#include <vector>

#include "engine/simulation.hpp"
#include "run/metrics_rows.hpp"
#include "run/run.hpp"

namespace tubeswarm::test {

template <class Command>
void scripted_step(const Scene& scene, State& state, Command&& command, std::vector<MetricsRow>* rows = nullptr) {
  project_robots(scene, state);
  command(state);
  apply_control(scene, state);
  step_physics(scene, state);
  remove_exits(scene, state);
  record_contacts(scene, state);
  measure_distances(scene, state);
  if (const auto row = MetricsRows::record(scene, state); row && rows) rows->push_back(*row);
  watch_safety(scene, state);
}

}  // namespace tubeswarm::test
