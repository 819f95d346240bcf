// A step of the simulation with the controller's stages replaced by a script: `command` sets the velocities,
// then Box2D steps and every recording stage runs as in step(). For tests that need robots to collide.
#pragma once

#include "run.hpp"
#include "metrics_rows.hpp"
#include "simulation.hpp"

namespace tubeswarm::test {

template <class Command>
void scripted_step(const Scene& scene, State& state, Command&& command) {
  project_robots(scene, state);
  command(state);
  apply_control(scene, state);
  step_physics(scene, state);
  remove_exits(scene, state);
  record_contacts(scene, state);
  measure_distances(scene, state);
  MetricsRows::record(scene, state);
  watch_safety(scene, state);
}

}  // namespace tubeswarm::test
