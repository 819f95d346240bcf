#include "simulation.hpp"

#include <algorithm>
#include <cmath>

#include "controller.hpp"

namespace tubeswarm {

namespace {

bool output_step(const Scene& scene, const State& state) {
  return state.step % scene.output.every == 0 || state.step == scene.total_steps();
}

}  // namespace

long Scene::total_steps() const {
  return std::lround(simulation.duration / simulation.dt);
}

const char* to_string(ControllerType type) {
  return type == ControllerType::FlowAdaptive ? "flow_adaptive" : "baseline";
}

State initial_state(const Scene& scene) {
  State s;
  const int n = scene.robot_count();
  s.pos.resize(2, n);
  for (int i = 0; i < n; ++i) s.pos.col(i) = scene.initial_positions[i];
  s.vel.setZero(2, n);
  s.u123.setZero(2, n);
  s.u4.setZero(2, n);
  s.grad_rho_hat.setZero(2, n);
  s.grad_rho_d.setZero(2, n);
  s.rho_hat.assign(n, 0.0);
  s.exit_time.assign(n, NAN);
  s.coord.resize(n);
  s.frame.resize(n);
  s.active.resize(n);
  for (int i = 0; i < n; ++i) {
    s.active[i] = i;
    const TubeLocation loc = scene.tube.locate(s.pos.col(i));
    s.coord[i] = loc.q;
    s.frame[i] = loc.frame;
  }
  s.projected_step = 0;
  s.physics = std::make_unique<PhysicsWorld>(scene);
  record_metrics(scene, s);
  return s;
}

void project_robots(const Scene& scene, State& state) {
  if (state.projected_step == state.step) return;  // already done for these positions by remove_exits
  state.projected_step = state.step;
  for (int i : state.active) {
    const TubeLocation loc = scene.tube.locate(state.pos.col(i), state.coord[i].l);
    state.coord[i] = loc.q;
    state.frame[i] = loc.frame;
  }
}

void estimate_density(const Scene& scene, State& state) {
  std::vector<double> l;
  l.reserve(state.active.size());
  for (int i : state.active) l.push_back(state.coord[i].l);
  state.occupied = occupied_region(scene.tube, l);
  kernel_density_at_robots(state.pos, state.active, scene.controller.h, state.rho_hat, state.grad_rho_hat);
  for (int i : state.active) {
    state.grad_rho_d.col(i) = desired_density(scene.tube, state.occupied, state.coord[i], state.frame[i]).grad;
  }
}

void compute_control(const Scene& scene, State& state) {
  const ControllerParams& c = scene.controller;
  const RobotParams& r = scene.robots;
  const double reach = r.safety_radius + r.avoidance_radius;  // neighbour set N_m,i
  state.grid.build(state.pos, state.active, reach);
  for (int i : state.active) {
    const CurveFrame& frame = state.frame[i];
    Vec2 u_avoid = Vec2::Zero();
    state.grid.for_each_within(i, reach, [&](int j, double d) {
      u_avoid += u_avoid_pair(c, r, state.pos.col(i) - state.pos.col(j), d);
    });
    const Vec2 u123 = u_line(c, frame) + u_avoid + u_keep(c, r, scene.tube, frame, state.coord[i]);
    state.u123.col(i) = u123;
    if (c.type == ControllerType::FlowAdaptive) {
      const Vec2 u4 = u_density(c, state.rho_hat[i], state.grad_rho_hat.col(i), state.grad_rho_d.col(i), u123);
      state.u4.col(i) = u4;
      state.vel.col(i) = saturate(u123 + u4, c.v_max);  // v_i, eq. (controller)
    } else {
      state.vel.col(i) = saturate(u123, c.v_max);  // w_i, the baseline
    }
  }
}

void apply_control(const Scene&, State& state) {
  for (int i : state.active) state.physics->set_velocity(i, state.vel.col(i));
}

void step_physics(const Scene& scene, State& state) {
  const SimulationParams& sim = scene.simulation;
  state.physics->step(sim.dt, sim.velocity_iterations, sim.position_iterations);
  ++state.step;
  state.time = static_cast<double>(state.step) * sim.dt;
  for (int i : state.active) state.pos.col(i) = state.physics->position(i);
}

void remove_exits(const Scene& scene, State& state) {
  project_robots(scene, state);
  if (scene.tube.closed()) return;  // a loop has no exit
  std::erase_if(state.active, [&](int i) {
    if (state.coord[i].l < scene.tube.length()) return false;
    state.exit_time[i] = state.time;
    state.physics->remove(i);
    return true;
  });
}

void record_contacts(const Scene&, State& state) {
  for (const ContactEvent& e : state.physics->take_contacts(state.time)) {
    (e.kind == ContactKind::RobotRobot ? state.contacts_robot_robot : state.contacts_robot_wall)++;
    if (state.contact_events.size() < kMaxContactEvents) state.contact_events.push_back(e);
  }
}

void record_metrics(const Scene& scene, State& state) {
  // Nearest neighbours and wall distances every step, so the minima miss no step.
  state.grid.build(state.pos, state.active, scene.robots.safety_radius + scene.robots.avoidance_radius);
  // d_t, the distance to the wall along the cross-section, bounds the Euclidean one from above.
  double nearest_sum = 0.0, nearest_min = INFINITY, section_min = INFINITY;
  for (int i : state.active) {
    const Curvilinear& q = state.coord[i];
    section_min = std::min(section_min, q.lambda >= 0.0 ? scene.tube.r_u(q.l).value - q.lambda
                                                        : scene.tube.r_d(q.l).value + q.lambda);
  }
  double wall_min = section_min;
  for (int i : state.active) {
    const double d = state.grid.nearest_distance(i);
    nearest_sum += d;
    nearest_min = std::min(nearest_min, d);
    wall_min = scene.walls.distance(state.pos.col(i), wall_min);
  }
  state.min_robot_distance = std::min(state.min_robot_distance, nearest_min);
  state.min_wall_distance = std::min(state.min_wall_distance, wall_min);
  state.min_section_wall_distance = std::min(state.min_section_wall_distance, section_min);
  if (!output_step(scene, state)) return;

  MetricsRow row;
  row.t = state.time;
  row.in_tube = static_cast<int>(state.active.size());
  row.exited = state.exited();
  row.amd = state.active.size() > 1 ? nearest_sum / static_cast<double>(state.active.size()) : NAN;
  row.min_robot_distance = state.active.size() > 1 ? nearest_min : NAN;
  row.min_wall_distance = state.active.empty() ? NAN : wall_min;
  std::vector<double> l;
  for (int i : state.active) l.push_back(state.coord[i].l);
  row.density_l2_error = density_l2_error(scene.tube, occupied_region(scene.tube, l), state.pos,
                                          state.active, scene.controller.h);
  row.contacts_robot_robot = state.contacts_robot_robot;
  row.contacts_robot_wall = state.contacts_robot_wall;
  state.rows.push_back(row);
}

void step(const Scene& scene, State& state) {
  project_robots(scene, state);
  estimate_density(scene, state);
  compute_control(scene, state);
  apply_control(scene, state);
  step_physics(scene, state);
  remove_exits(scene, state);
  record_contacts(scene, state);
  record_metrics(scene, state);
}

bool run(const Scene& scene, State& state, const std::function<bool(const State&)>& keep_going) {
  const long steps = scene.total_steps();
  while (state.step < steps) {
    if (keep_going && !keep_going(state)) return false;
    step(scene, state);
  }
  return true;
}

}  // namespace tubeswarm
