// One step of the simulation as named stages in the paper's order (style.md 2), and the run loop.
#pragma once

#include <functional>

#include "scene.hpp"
#include "state.hpp"

namespace tubeswarm {

// The state at t = 0: Box2D world built, robots projected, the first metrics row recorded.
State initial_state(const Scene& scene);

// The stages, each reading the scene and advancing the state.
void project_robots(const Scene& scene, State& state);    // <l_i, lambda_i> of every robot in the tube
void estimate_density(const Scene& scene, State& state);  // R_O, rho_hat, grad rho_hat, grad rho_d
void compute_control(const Scene& scene, State& state);   // u1..u4 and v_i (or w_i), from a frozen snapshot
void apply_control(const Scene& scene, State& state);     // velocities onto the Box2D bodies
void step_physics(const Scene& scene, State& state);      // Box2D integrates and resolves contacts
void remove_exits(const Scene& scene, State& state);      // robots with l >= L leave (Assumption 4)
void record_contacts(const Scene& scene, State& state);   // contacts Box2D saw begin
void record_metrics(const Scene& scene, State& state);    // running minima; a row on output steps
void watch_safety(const Scene& scene, State& state);      // the envelope's breaches and near misses, stalls

// Advances the state by one step of scene.simulation.dt.
void step(const Scene& scene, State& state);

// The same step, but the step's metrics and safety watch are left pending, and computed during the next
// step's Box2D step on a second thread, which they do not depend on (with state.threads >= 2 and at least
// kParallelThreshold robots; otherwise it is step()). The results are step()'s, bit for bit, once settle() has computed what is still pending: a
// caller reads the state's metrics only after settle().
void step_overlapped(const Scene& scene, State& state);
void settle(const Scene& scene, State& state);

enum class RunOutcome {
  Completed,  // the duration was reached
  Stopped,    // keep_going said stop (an interrupt)
  Fault,      // a robot's state became non-finite: state.fault says where
};

// Steps (overlapped) until the duration is reached, keep_going returns false, or a fault is raised; settled.
// keep_going may take what it needs of the state (RunFiles::drain) before each step.
RunOutcome run(const Scene& scene, State& state, const std::function<bool(State&)>& keep_going = {});

}  // namespace tubeswarm
