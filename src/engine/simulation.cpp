#include "engine/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cxxabi.h>
#include <optional>
#include <thread>

#include "base/parallel.hpp"
#include "base/stopwatch.hpp"
#include "engine/consensus.hpp"
#include "engine/controller.hpp"
#include "engine/controllers/api_vectors.hpp"
#include "engine/controllers/controller_factory.hpp"
#include "engine/inflow.hpp"
#include "engine/physics.hpp"
#include "engine/robot_model.hpp"
#include "engine/safety_filter.hpp"
#include "engine/sections.hpp"
#include "engine/swarm.hpp"

namespace tubeswarm {

namespace {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Adds the wall time of one stage to its counter.
template <class Stage>
void timed(double& seconds, Stage&& stage) {
  const Clock::time_point start = Clock::now();
  stage();
  seconds += seconds_since(start);
}

// Raises a fault for the first robot in the tube whose value is not finite; false if there is one.
template <class Value>
bool all_finite(State& state, const char* stage, const char* what, Value&& value) {
  if (state.fault.raised) return false;
  for (int i : state.active) {
    if (std::isfinite(value(i))) continue;
    state.fault = {true, state.step, i, stage, what};
    return false;
  }
  return true;
}

}  // namespace

State initial_state(const Scene& scene, std::unique_ptr<api::Controller> controller) {
  State s;
  const int n = scene.robot_count(), placed = scene.placed_count();
  s.threads = resolve_threads(scene.simulation.threads);
  s.pos.setConstant(2, n, NAN);  // the ids reserved for arrivals are nowhere until they enter
  for (int i = 0; i < placed; ++i) s.pos.col(i) = scene.initial_positions[i];
  s.vel.setZero(2, n);
  s.u1.setZero(2, n);
  s.u2.setZero(2, n);
  s.u3.setZero(2, n);
  s.u123.setZero(2, n);
  s.u4.setZero(2, n);
  s.grad_rho_hat.setZero(2, n);
  s.grad_rho_d.setZero(2, n);
  s.rho_hat.assign(n, 0.0);
  s.rho_d.assign(n, 0.0);
  s.in_tube.assign(n, 0);
  std::fill_n(s.in_tube.begin(), placed, 1);
  s.left.assign(n, 0);
  s.exit_time.assign(n, NAN);
  s.coord.assign(n, Curvilinear{NAN, NAN});
  s.frame.resize(n);
  s.active.resize(placed);
  s.scratch_l.reserve(n);
  s.scratch_nearest.assign(n, 0.0);
  s.scratch_wall.assign(n, 0.0);
  std::fill(s.scratch_wall.begin() + placed, s.scratch_wall.end(), NAN);  // an id not yet entered has no wall
  s.scratch_density.reserve(14 * static_cast<size_t>(n));  // kDensityChunks x (rho, grad) per robot, and x, y
  std::vector<TubeLocation> scratch;
  const std::vector<TubeLocation>& located = located_swarm(scene, scratch);
  for (int i = 0; i < placed; ++i) {
    s.active[i] = i;
    s.coord[i] = located[static_cast<size_t>(i)].q;
    s.frame[i] = located[static_cast<size_t>(i)].frame;
  }
  s.centre = s.pos;
  s.heading.assign(n, 0.0);
  s.body_velocity.setZero(2, n);
  s.turn_rate.assign(n, 0.0);
  if (model_spec(scene.robots.model).turns) {
    // Unicycles start along the curve's tangent at their cross-section, unless the placement gives their
    // headings; the controller steers the point ahead of each centre, which is then located anew.
    for (int i = 0; i < placed; ++i) {
      const double given = i < static_cast<int>(scene.initial_headings.size()) ? scene.initial_headings[i] : NAN;
      s.heading[i] = std::isfinite(given) ? given : std::atan2(s.frame[i].tangent.y(), s.frame[i].tangent.x());
      s.pos.col(i) = controlled_point(scene.robots, s.centre.col(i), s.heading[i]);
      const TubeLocation loc = scene.tube.locate(s.pos.col(i), s.coord[i].l);
      s.coord[i] = loc.q;
      s.frame[i] = loc.frame;
    }
  }
  s.projected_step = 0;
  s.perturbation.start(scene.robots, scene.simulation.seed, s.pos, s.coord, s.frame);
  s.physics = std::make_unique<PhysicsWorld>(scene, s.heading, model_spec(scene.robots.model).turns);
  s.controller = controller ? std::move(controller) : make_controller(scene, s.threads);
  s.controller_needs = s.controller->needs();
  s.estimate.assign(n, api::Estimate{NAN, NAN, NAN, NAN});
  s.filtered.assign(n, 0);
  s.filter_change.assign(n, 0.0);
  s.filter_infeasible.assign(n, 0);
  s.filter_relaxation.assign(n, 0.0);
  s.stalls.reset(n);
  s.breaching.assign(n, 0);
  start_inflow(scene, s);
  s.section_counts.reset(n, scene.output.sections.size());
  for (int i : s.active) s.section_counts.enter(i, s.coord[i].l);
  measure_distances(scene, s);
  watch_safety(scene, s);
  if (scene.arena.robotarium_checks) check_robotarium(scene.arena, s.centre, s.heading, s.active, s.robotarium);
  return s;
}

void project_robots(const Scene& scene, State& state) {
  if (state.projected_step == state.step) return;  // already done for these positions by remove_exits
  state.projected_step = state.step;
  parallel_for(state.threads, state.active.size(), [&](size_t k) {
    const int i = state.active[k];
    const TubeLocation loc = scene.tube.locate(state.pos.col(i), state.coord[i].l);
    state.coord[i] = loc.q;
    state.frame[i] = loc.frame;
  });
}

const OccupiedRegion& occupied_now(const Scene& scene, const State& state) {
  auto& cache = state.occupied_at_end;
  if (cache.step != state.step || state.projected_step != state.step) {
    state.active_l(cache.l);
    cache.region = occupied_region(scene.tube, cache.l);
    cache.step = state.projected_step == state.step ? state.step : -1;  // positions not projected yet: no cache
  }
  return cache.region;
}

void estimate_density(const Scene& scene, State& state) {
  state.active_l(state.scratch_l);
  state.occupied = occupied_region(scene.tube, state.scratch_l);
  const ControllerParams& c = scene.controller;
  // w_i has no u4: nothing reads the density, unless the controller's own estimates are to be judged by it.
  if (!state.controller_needs.density && !state.controller_needs.estimates) return;
  KernelNeighbours neighbours;
  if (c.kde_cutoff > 0.0) {
    neighbours.radius = c.kde_cutoff * c.h;
    state.density_grid.build(state.pos, state.active, 0.5 * neighbours.radius);
    neighbours.grid = &state.density_grid;
    neighbours.vectorised = c.kde_method == KdeMethod::Fast;
  }
  kernel_density_at_robots(state.pos, state.active, c.h, neighbours, state.threads, state.rho_hat,
                           state.grad_rho_hat, state.scratch_density);
  parallel_for(state.threads, state.active.size(), [&](size_t k) {
    const int i = state.active[k];
    const DensitySample desired = desired_density(scene.tube, state.occupied, state.coord[i], state.frame[i]);
    state.rho_d[i] = desired.rho;
    state.grad_rho_d.col(i) = desired.grad;
  });
}

// Longer than most: the control law of model.md section 5, term by term in one loop over the robots, so
// that it reads against the equations.
void controller_inputs(const Scene& scene, State& state) {
  const ControllerParams& c = scene.controller;
  const RobotParams& r = scene.robots;
  const double reach = r.safety_radius + r.avoidance_radius;  // neighbour set N_m,i
  state.grid.build(state.pos, state.active, reach);
  const size_t n = state.active.size();
  const api::Needs needs = state.controller_needs;
  state.control_in.resize(n);
  // The safe-navigation terms are the tool's, whatever the controller: what it reads (controller_api.hpp).
  parallel_for(state.threads, n, [&](size_t k) {
    const int i = state.active[k];
    const CurveFrame& frame = state.frame[i];
    Vec2 u_avoid = Vec2::Zero();
    state.grid.for_each_within(i, reach, [&](int j, double d) {
      u_avoid += u_avoid_pair(c, r, state.pos.col(i) - state.pos.col(j), d);
    });
    const Vec2 u_tube = c.tube_keeping == TubeKeeping::Section
                            ? u_keep(c, r, scene.tube, frame, state.coord[i])
                            : u_keep_euclidean(c, r, scene.tube, scene.walls, frame, state.coord[i], state.pos.col(i));
    const Vec2 u1 = u_line(c, frame);
    const Vec2 u123 = u1 + u_avoid + u_tube;
    state.u1.col(i) = u1;
    state.u2.col(i) = u_avoid;
    state.u3.col(i) = u_tube;
    state.u123.col(i) = u123;
    api::RobotInput& in = state.control_in[k];
    in.id = i;
    in.p = to_api(state.pos.col(i));
    in.l = state.coord[i].l;
    in.lambda = state.coord[i].lambda;
    in.tangent = to_api(frame.tangent);
    in.normal = to_api(frame.normal);
    in.curvature = frame.curvature;
    in.u_line = to_api(u1);
    in.u_avoid = to_api(u_avoid);
    in.u_keep = to_api(u_tube);
    in.u_safe = to_api(u123);
    in.last_command = to_api(state.vel.col(i));
    if (needs.density) {
      in.rho_hat = state.rho_hat[i];
      in.grad_rho_hat = to_api(state.grad_rho_hat.col(i));
      in.grad_rho_d = to_api(state.grad_rho_d.col(i));
    }
  });
}

void compute_control(const Scene& scene, State& state) {
  controller_inputs(scene, state);
  const ControllerParams& c = scene.controller;
  const size_t n = state.active.size();
  const api::Needs needs = state.controller_needs;
  // The controller combines them into v_i.
  state.control_command.assign(n, api::Vector{});
  state.control_u4.assign(n, api::Vector{});
  state.control_estimate.assign(needs.estimates ? n : 0, api::Estimate{});
  state.links.clear();
  api::StepInput in{state.step, state.time, state.control_in.data(), static_cast<int>(n), state.occupied.l_b,
                    state.occupied.l_f, state.occupied.A};
  api::StepOutput out;
  out.command = state.control_command.data();
  out.u4 = state.control_u4.data();
  out.estimate = needs.estimates ? state.control_estimate.data() : nullptr;
  out.sink = &state.links;
  out.link = [](void* sink, int a, int b) { static_cast<std::vector<std::pair<int, int>>*>(sink)->emplace_back(a, b); };
  // A controller that throws (a plugin's, with anything) is a runtime fault at this step: the steps before
  // are kept, as for any fault, and the outputs are marked incomplete.
  std::string thrown;
  try {
    state.controller->control(in, out);
  } catch (const std::exception& e) {
    thrown = std::string("the controller threw: ") + e.what();
  } catch (abi::__forced_unwind&) {
    throw;  // the thread is being cancelled (an interpreter exiting under a Python controller): let it end
  } catch (...) {
    thrown = "the controller threw something that is not a std::exception";
  }
  if (!thrown.empty() && !state.fault.raised)  // the checks after the stage then stop the step
    state.fault = {true, state.step, n > 0 ? state.active.front() : -1, "control", thrown};
  parallel_for(state.threads, n, [&](size_t k) {
    const int i = state.active[k];
    state.vel.col(i) = to_vec2(state.control_command[k]);
    state.u4.col(i) = to_vec2(state.control_u4[k]);
    if (needs.estimates) state.estimate[i] = state.control_estimate[k];
  });
  // Every command held to v_max, a plugin's too (the speed the scene says robots have), before the safety
  // filter sees it: the filter's answer is then what the body is driven at.
  const double v_max = c.v_max;
  for (int i : state.active) {
    double speed = state.vel.col(i).norm();
    if (std::isinf(speed)) speed = state.vel.col(i).stableNorm();  // |v| near 1e154: the plain norm overflows
    if (speed > v_max * (1.0 + 1e-12)) {
      state.vel.col(i) *= v_max / speed;
      ++state.commands_held;
    }
  }
  if (needs.estimates) {
    std::erase_if(state.links, [&](const std::pair<int, int>& e) {  // only links between robots in the tube
      return std::max(e.first, e.second) >= scene.robot_count() || std::min(e.first, e.second) < 0 ||
             !std::binary_search(state.active.begin(), state.active.end(), e.first) ||
             !std::binary_search(state.active.begin(), state.active.end(), e.second);
    });
    state.graph_components = connected_components(scene.robot_count(), state.active, state.links);
    state.estimate_step = state.step;
  }
}

namespace {

// The velocities robot i's body can take in this step: a disc around 0 of radius v_max for the models that
// take the command at once (a unicycle's controlled point too), a disc of radius max_acceleration dt around
// its present velocity for the double integrator (robot_model.cpp), which stays within v_max too.
ReachDisc reach_of(const Scene& scene, const State& state, int i) {
  const RobotParams& r = scene.robots;
  if (model_spec(r.model).inertial) return {state.body_velocity.col(i), r.max_acceleration * scene.simulation.dt};
  return {Vec2::Zero(), scene.controller.v_max};
}

}  // namespace

void filter_commands(const Scene& scene, State& state) {
  if (scene.safety.filter == SafetyFilter::None) return;
  const double rs = scene.robots.safety_radius, dt = scene.simulation.dt, gamma = scene.safety.gamma(dt);
  // No body moves faster (robot_model.cpp); a double integrator's filtered velocity lies in its reach disc,
  // which may stick out of the v_max disc by up to one step's acceleration.
  const bool inertial = model_spec(scene.robots.model).inertial;
  const double a = scene.robots.max_acceleration;
  const double v_bound = scene.controller.v_max + (inertial ? a * dt : 0.0);
  // Beyond these a condition cannot bind (barrier_reach): the least share is kShareAhead, walls take all.
  // A double integrator cannot stop at once: its conditions keep the braking distance of its closing speed
  // (two bodies braking: at twice the deceleration), and bind that much further out. A margin that makes it
  // slow earlier, not a guarantee (docs/safety.md).
  const double pair_braking = inertial ? braking_distance(2.0 * v_bound, 2.0 * a) : 0.0;
  const double wall_braking = inertial ? braking_distance(v_bound, a) : 0.0;
  // Positions seen late or with noise (robots.latency_steps, robots.noise.position) may be this far off the
  // true ones: the conditions keep it, twice for a pair.
  const double seen = seen_position_error(scene.robots.latency_steps, v_bound, dt, scene.robots.position_noise);
  const double pair_reach =
      2.0 * rs + kFilterClearance + 2.0 * seen + pair_braking + barrier_reach(v_bound, dt, gamma, kShareAhead);
  const double wall_reach = rs + kFilterClearance + seen + wall_braking + barrier_reach(v_bound, dt, gamma, 1.0);
  const double length = scene.tube.length();
  const bool loop = scene.tube.closed();
  state.filter_scratch.resize(static_cast<size_t>(std::max(1, state.threads)));
  parallel_for(state.threads, state.active.size(), [&](size_t k) {
    const int i = state.active[k];
    const Vec2 p = state.pos.col(i);
    State::FilterScratch& scratch = state.filter_scratch[static_cast<size_t>(omp_thread())];
    std::vector<HalfPlane>& planes = scratch.planes;
    planes.clear();
    state.grid.for_each_within(i, pair_reach, [&](int j, double d) {
      if (!(d > 0.0)) return;  // coincident: no direction to keep apart along; Box2D's contact reports it
      double dl = state.coord[i].l - state.coord[j].l;
      if (loop) dl = std::remainder(dl, length);
      const Vec2 offset = p - state.pos.col(j);
      const double braking =
          inertial ? braking_distance(-offset.dot(state.body_velocity.col(i) - state.body_velocity.col(j)) / d, 2.0 * a) : 0.0;
      planes.push_back(
          pair_condition(offset, d, rs, pair_share(dl, rs), gamma, dt, yield_angle(dl, rs), v_bound, braking + 2.0 * seen));
    });
    std::vector<Walls::Piece>& pieces = scratch.pieces;
    scene.walls.pieces_within(p, wall_reach, pieces);
    for (const Walls::Piece& w : pieces)
      if (w.distance > 0.0) {
        const Vec2 g = (p - w.point) / w.distance;
        const double braking = inertial ? braking_distance(-g.dot(state.body_velocity.col(i)), a) : 0.0;
        planes.push_back(wall_condition(p - w.point, w.distance, rs, gamma, dt, braking + seen));
      }
    const Vec2 command = state.vel.col(i);
    const FilteredCommand f = nearest_safe_velocity(command, reach_of(scene, state, i), planes);
    state.vel.col(i) = f.velocity;
    state.filtered[i] = f.changed;
    state.filter_change[i] = f.changed ? (f.velocity - command).norm() : 0.0;
    state.filter_infeasible[i] = !f.feasible;
    state.filter_relaxation[i] = f.relaxation;
  });
  long robots = 0;
  for (State::FilterTotals* t : {&state.filter_totals, &state.filter_since_row}) {
    robots = 0;
    for (int i : state.active) {  // in index order: the same totals on any number of threads
      if (!state.filtered[i]) continue;
      ++robots;
      t->infeasible += state.filter_infeasible[i];
      t->max_change = std::max(t->max_change, state.filter_change[i]);
      t->max_relaxation = std::max(t->max_relaxation, state.filter_relaxation[i]);
    }
    t->robot_steps += robots;
    t->steps += robots > 0;
    t->max_robots = std::max(t->max_robots, robots);
  }
}

void apply_control(const Scene& scene, State& state) {
  Perturbation& noise = state.perturbation;
  const double dt = scene.simulation.dt;
  for (int i : state.active) {
    if (scene.robots.dropout > 0.0) {  // the command is lost: the robot keeps the one before
      if (noise.chance(scene.robots.dropout)) state.vel.col(i) = noise.last_command.col(i);
      noise.last_command.col(i) = state.vel.col(i);
    }
    bool limited = false;
    BodyMotion m = body_motion(scene.robots, RobotCommand{state.vel.col(i)},
                                     BodyState{state.heading[i], state.body_velocity.col(i)}, scene.simulation.dt, &limited);
    state.wheels_limited += limited;
    if (scene.robots.velocity_noise > 0.0) m.velocity += scene.robots.velocity_noise * state.perturbation.gaussian();
    if (m.velocity.norm() * dt > kMaxStepTranslation && !state.fault.raised)  // Box2D would clip it in silence
      state.fault = {true, state.step, i, "control",
                     "its velocity of " + std::to_string(m.velocity.norm()) + " m/s moves it more than the " +
                         std::to_string(kMaxStepTranslation) + " m Box2D moves a body in one step (b2_maxTranslation)"};
    state.body_velocity.col(i) = m.velocity;
    state.turn_rate[i] = m.turn_rate;
    state.physics->drive(i, m);
  }
}

namespace {

// The step's end: the clock advanced, the bodies' positions read back.
void read_positions(const Scene& scene, State& state) {
  ++state.step;
  state.time = static_cast<double>(state.step) * scene.simulation.dt;
  if (!model_spec(scene.robots.model).turns) {
    for (int i : state.active) state.centre.col(i) = state.pos.col(i) = state.physics->position(i);
    return;
  }
  for (int i : state.active) {
    state.centre.col(i) = state.physics->position(i);
    state.heading[i] = state.physics->heading(i);
    state.pos.col(i) = controlled_point(scene.robots, state.centre.col(i), state.heading[i]);
  }
}

}  // namespace

void step_physics(const Scene& scene, State& state) {
  const SimulationParams& sim = scene.simulation;
  state.physics->step(sim.dt, sim.velocity_iterations, sim.position_iterations);
  read_positions(scene, state);
}

void remove_exits(const Scene& scene, State& state) {
  project_robots(scene, state);
  if (scene.tube.closed()) return;  // a loop has no exit
  std::erase_if(state.active, [&](int i) {
    if (state.coord[i].l < scene.tube.length()) return false;
    state.exit_time[i] = state.time;
    state.exits.push_back(state.time);
    ++state.inflow.laps[static_cast<size_t>(i)];
    state.in_tube[static_cast<size_t>(i)] = 0;
    state.section_counts.last_l[static_cast<size_t>(i)] = NAN;
    state.stalls.left(i, state.time);
    state.physics->remove(i);
    if (scene.inflow.recycle)
      recycle_robot(state, i);  // back to the entrance's queue, its id kept
    else
      state.left[static_cast<size_t>(i)] = 1;
    return true;
  });
}

void record_contacts(const Scene&, State& state) {
  for (ContactEvent e : state.physics->contacts()) {
    e.time = state.time;
    e.step = state.step;
    if (e.phase == ContactPhase::Begin)
      (e.kind == ContactKind::RobotRobot ? state.contacts_robot_robot : state.contacts_robot_wall)++;
    state.contact_totals.add(e);
    state.contact_events.push_back(e);
  }
  state.physics->clear_contacts();
}

void watch_safety(const Scene& scene, State& state) {
  // Uses measure_distances' neighbour grid (cells of r_s + r_a >= 2 r_s + margin), nearest distances and wall
  // distances (exact below r_s + margin).
  const double rs = scene.robots.safety_radius, margin = scene.safety.margin;
  const double pair_bound = 2.0 * rs;
  std::fill(state.breaching.begin(), state.breaching.end(), 0);
  for (int i : state.active) {  // in index order: the same record on any number of threads
    const Vec2 p = state.pos.col(i);
    if (state.scratch_nearest[i] < pair_bound + margin)
      state.grid.for_each_within(i, pair_bound + margin, [&](int j, double d) {
        if (j <= i || d >= pair_bound + margin) return;
        state.envelope.observe(EnvelopeKind::RobotRobot, i, j, d, pair_bound, 0.5 * (p + state.pos.col(j)), state.step,
                               state.time);
        if (d < pair_bound) state.breaching[i] = state.breaching[j] = 1;
      });
    const double d_t = scene.tube.wall_gap(state.coord[i]), d_w = state.scratch_wall[i];
    if (d_t < rs + margin) state.envelope.observe(EnvelopeKind::SectionWall, i, -1, d_t, rs, p, state.step, state.time);
    if (d_w < rs + margin) state.envelope.observe(EnvelopeKind::Wall, i, -1, d_w, rs, p, state.step, state.time);
    if (d_t < rs || d_w < rs) state.breaching[i] = 1;
    state.stalls.observe(i, p, state.coord[i].l, state.time, scene.safety.stall_speed * scene.safety.stall_seconds,
                         scene.safety.stall_seconds);
  }
  state.envelope.end_step(state.step);
}

namespace {

void measure_distances_on(const Scene& scene, State& state, int threads) {
  // Nearest neighbours and wall distances every step, so the minima miss no step. d_t bounds the
  // Euclidean wall distance from above, so the smallest d_t caps every robot's wall search; so does
  // r_s + margin, below which watch_safety needs each robot's exact distance: the larger of the two.
  state.grid.build(state.pos, state.active, scene.robots.safety_radius + scene.robots.avoidance_radius);
  double section_min = INFINITY;
  for (int i : state.active) section_min = std::min(section_min, scene.tube.wall_gap(state.coord[i]));
  const double wall_limit = std::max(section_min, scene.robots.safety_radius + scene.safety.margin);
  parallel_for(threads, state.active.size(), [&](size_t k) {
    const int i = state.active[k];
    state.scratch_nearest[i] = state.grid.nearest_distance(i);
    state.scratch_wall[i] = scene.walls.distance(state.pos.col(i), wall_limit);
  });
  State::Distances& d = state.distances;
  d = {0.0, INFINITY, section_min, state.step};
  for (int i : state.active) {  // reductions in index order: the same on any number of threads
    d.nearest_sum += state.scratch_nearest[i];
    d.nearest_min = std::min(d.nearest_min, state.scratch_nearest[i]);
    d.wall_min = std::min(d.wall_min, state.scratch_wall[i]);
  }
  state.min_robot_distance = std::min(state.min_robot_distance, d.nearest_min);
  state.min_wall_distance = std::min(state.min_wall_distance, d.wall_min);
  state.min_section_wall_distance = std::min(state.min_section_wall_distance, section_min);
  if (state.step > 0) {  // the run's own minima, apart from the placement it was given at t = 0
    State::Minima& m = state.minima_after_start;
    m.robot = std::min(m.robot, d.nearest_min);
    m.wall = std::min(m.wall, d.wall_min);
    m.section_wall = std::min(m.section_wall, section_min);
  }
}

}  // namespace

void measure_distances(const Scene& scene, State& state) { measure_distances_on(scene, state, state.threads); }

namespace {

// The stages that measure the step's outcome without changing its course: the distances, then the safety watch.
void observe(const Scene& scene, State& state, int threads) {
  State::StageSeconds& t = state.stage_seconds;
  timed(t.metrics, [&] { measure_distances_on(scene, state, threads); });
  timed(t.safety, [&] {
    watch_safety(scene, state);
    if (scene.arena.robotarium_checks)
      check_robotarium(scene.arena, state.centre, state.heading, state.active, state.robotarium);
  });
  state.observation_pending = false;
}

// One step; with `overlap`, the previous step's pending observation runs beside Box2D's step, and this
// step's is left pending. It reads positions, coordinates, the active set, the time and the contact counts,
// none of which changes before Box2D's step has ended; everything it writes (its grids, distances,
// minima, envelope and stalls) no stage before then reads.
// The controller's view swapped into the state for its stages, and back (position noise and latency): the
// projection, density and control see the perturbed positions, the physics, metrics and exits the true ones.
class ControllerView {
 public:
  ControllerView(const Scene& scene, State& state) : state_(state), on_(perceives(scene.robots)) {
    if (!on_) return;
    state.perturbation.sense(scene.robots, state.pos, state.active);
    swap();
    true_projected_ = state.projected_step;
    state.projected_step = -1;  // project the seen positions
  }
  ~ControllerView() {
    if (!on_) return;
    swap();
    state_.projected_step = true_projected_;
  }
  ControllerView(const ControllerView&) = delete;
  ControllerView& operator=(const ControllerView&) = delete;

 private:
  void swap() {
    Perturbation& p = state_.perturbation;
    state_.pos.swap(p.seen);
    state_.coord.swap(p.seen_coord);
    state_.frame.swap(p.seen_frame);
  }
  State& state_;
  bool on_;
  long true_projected_ = -1;
};

void advance(const Scene& scene, State& state, bool overlap) {
  State::StageSeconds& t = state.stage_seconds;
  auto coord = [&](int i) { return state.coord[i].l + state.coord[i].lambda; };
  std::optional<ControllerView> view(std::in_place, scene, state);
  timed(t.projection, [&] { project_robots(scene, state); });
  if (!all_finite(state, "projection", "its curvilinear coordinates <l, lambda> are not finite", coord)) return;
  timed(t.density, [&] { estimate_density(scene, state); });
  if (!all_finite(state, "density", "its density estimate rho_hat or its gradient is not finite",
                  [&](int i) { return state.rho_hat[i] + state.grad_rho_hat.col(i).sum() + state.grad_rho_d.col(i).sum(); }))
    return;
  timed(t.control, [&] { compute_control(scene, state); });
  // Each term, not only their saturated sum: an overflowing u4 scaled to 0 would vanish unseen.
  if (!all_finite(state, "control", "its safe-navigation term u1 + u2 + u3 is not finite (a gain too large?)",
                  [&](int i) { return state.u123.col(i).sum(); }) ||
      !all_finite(state, "control", "its density term u4 is not finite (k4 too large?)",
                  [&](int i) { return state.u4.col(i).sum(); }) ||
      !all_finite(state, "control", "its commanded velocity is not finite", [&](int i) { return state.vel.col(i).sum(); }))
    return;  // before Box2D sees it
  timed(t.filter, [&] { filter_commands(scene, state); });  // on what the controller saw, as a robot would
  if (!all_finite(state, "filter", "its filtered velocity is not finite", [&](int i) { return state.vel.col(i).sum(); }))
    return;
  view.reset();  // the true positions again
  timed(t.control, [&] { apply_control(scene, state); });
  if (state.fault.raised) return;  // a velocity Box2D cannot take, before it clips it
  const SimulationParams& sim = scene.simulation;
  if (state.observation_pending) {  // the last step's measures beside this step's Box2D step, one core each
    auto box2d = [&] { timed(t.physics, [&] { state.physics->step(sim.dt, sim.velocity_iterations, sim.position_iterations); }); };
    parallel_pair(box2d, [&] { observe(scene, state, 1); });
    timed(t.physics, [&] { read_positions(scene, state); });
  } else {
    timed(t.physics, [&] { step_physics(scene, state); });
  }
  if (!all_finite(state, "physics", "its position after the Box2D step is not finite", [&](int i) { return state.pos.col(i).sum(); }))
    return;
  timed(t.projection, [&] {
    project_robots(scene, state);
    count_crossings(scene, state);  // before exits: a robot reaching C(L) passed every section before it
    remove_exits(scene, state);
    admit_arrivals(scene, state);
  });
  timed(t.contacts, [&] { record_contacts(scene, state); });
  if (overlap)
    state.observation_pending = true;
  else
    observe(scene, state, state.threads);
}

}  // namespace

void step(const Scene& scene, State& state) {
  settle(scene, state);
  advance(scene, state, false);
}

void step_overlapped(const Scene& scene, State& state) {
  // Handing work to a second thread costs tens of microseconds a step on these machines: worth it only
  // for swarms whose metrics take longer (the threshold of the per-robot stages; docs/performance.md).
  advance(scene, state, state.threads >= 2 && state.active.size() >= kParallelThreshold);
}

void settle(const Scene& scene, State& state) {
  if (state.observation_pending) observe(scene, state, state.threads);
}

}  // namespace tubeswarm
