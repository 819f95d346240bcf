// One step of the simulation as named stages in the paper's order (docs/architecture.md); run.hpp steps it.
#pragma once

#include <memory>

#include "engine/scene.hpp"
#include "engine/state.hpp"

namespace tubeswarm {

// The state at t = 0: the physics world built, the robots projected, their distances measured. The scene's
// controller drives it, or `controller` if given (a Python controller: src/python/python_controller.hpp).
State initial_state(const Scene& scene, std::unique_ptr<api::Controller> controller = nullptr);

// The stages, each reading the scene and advancing the state.
void project_robots(const Scene& scene, State& state);    // <l_i, lambda_i> of every robot in the tube
void estimate_density(const Scene& scene, State& state);  // R_O, rho_hat, grad rho_hat, grad rho_d
void compute_control(const Scene& scene, State& state);   // u1..u4 and v_i (or w_i), from a frozen snapshot
// compute_control's first half: u1, u2, u3 and every robot's api::RobotInput (state.control_in) for the
// positions as they are; the Python module also asks for them between steps (Simulation.controller_input).
void controller_inputs(const Scene& scene, State& state);
void filter_commands(const Scene& scene, State& state);   // each command made safe by the barrier certificates
void apply_control(const Scene& scene, State& state);     // each command through the robot model onto its body
void step_physics(const Scene& scene, State& state);      // Box2D integrates and resolves contacts
void remove_exits(const Scene& scene, State& state);      // robots with l >= L leave (Assumption 4), or recycle
// count_crossings (sections.hpp) and admit_arrivals (inflow.hpp) run beside it, at the step's end.
void record_contacts(const Scene& scene, State& state);   // contacts Box2D saw begin
void measure_distances(const Scene& scene, State& state); // nearest neighbours, walls, running minima
void watch_safety(const Scene& scene, State& state);      // the envelope's breaches and near misses, stalls

// Advances the state by one step of scene.simulation.dt.
void step(const Scene& scene, State& state);

// The same step, but the step's measures (its distances and safety watch) are left pending, and computed
// during the next step's Box2D step on a second thread, which they do not depend on (with state.threads >= 2
// and at least kParallelThreshold robots; otherwise it is step()). The results are step()'s, bit for bit,
// once settle() has computed what is still pending: a caller reads the measures only after settle().
void step_overlapped(const Scene& scene, State& state);
void settle(const Scene& scene, State& state);

// R_O of the robots where they are now, at the end of the last step (state.occupied is the region the
// controller saw at its start): computed once a step, for the metrics rows and the frames alike.
const OccupiedRegion& occupied_now(const Scene& scene, const State& state);

}  // namespace tubeswarm
