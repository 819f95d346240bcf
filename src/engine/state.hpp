// The mutable state of one run, advanced by the stages of step() (docs/architecture.md): per-robot fields as
// contiguous arrays, the physics world, and the events the engine keeps until run/ writes them (contacts,
// envelope intervals, stalls); metrics rows leave through the run loop's observers, never through here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "base/neighbors.hpp"
#include "engine/contacts.hpp"
#include "engine/controller_api.hpp"
#include "engine/density.hpp"
#include "engine/metrics.hpp"
#include "engine/perturbation.hpp"
#include "engine/physics.hpp"
#include "engine/robotarium.hpp"
#include "engine/safety.hpp"
#include "engine/safety_filter.hpp"
#include "tube/walls.hpp"

namespace tubeswarm {

struct InflowState {  // robots.inflow, robots.recycle (inflow.hpp: the stages)
  struct Waiting {
    int robot = -1;        // a recycled robot, or -1: a new arrival, which takes its id as it enters
    double since = 0.0;    // [s] when it arrived (or left through C(L))
  };
  bool on = false;             // the scene has arrivals or recycling
  std::deque<Waiting> queue;   // in arrival order
  std::vector<int> entered;    // the ids that entered at the last step's end (bench replays them)
  int next_id = 0;             // the next id reserved for arrivals
  int queued_new = 0;          // new arrivals in the queue, ids not yet taken
  double owed = 0.0;           // regular arrivals: the rate's integral not yet turned into robots
  double next_candidate = 0.0; // [s] Poisson: the next candidate arrival of the thinned stream
  std::uint64_t draws = 0;     // Poisson: the draws so far (a counter-based stream of simulation.seed)
  size_t next_slot = 0;        // the slot tried first, round robin: entries spread across C(at)
  std::vector<int> laps;       // per robot, exits through C(L) so far
  std::vector<unsigned char> waiting;  // per robot: 1 while out of the world, before it enters or between laps
  struct Totals {
    long arrivals = 0;         // arrivals that joined the queue (or entered at once)
    long entered = 0;          // robots that entered the tube at C(at), recycled ones included
    long deferred = 0;         // arrivals that entered later than they arrived: every slot was taken
    long refused = 0;          // arrivals that never entered (when_blocked: refuse, or beyond the reserved ids)
    long recycled = 0;         // exits that went back to the entrance
    double wait_sum = 0.0;     // [s] over the robots that entered, time from arrival to entry
    size_t queue_max = 0;
  } totals;
};

struct SectionCounts {  // output.sections (sections.hpp: the stages)
  std::vector<double> last_l;          // [m] per robot, its l when last counted (NaN: not in the tube)
  std::vector<long> crossings;         // per section, net crossings since t = 0
  std::vector<long> measured;          // per section, net crossings at t >= output.measure_from
  std::vector<std::deque<std::pair<double, int>>> recent;  // per section, (time [s], +1 or -1) in the last window

  void reset(int robots, size_t sections) {
    last_l.assign(static_cast<size_t>(robots), std::numeric_limits<double>::quiet_NaN());
    crossings.assign(sections, 0);
    measured.assign(sections, 0);
    recent.assign(sections, {});
  }
  void enter(int robot, double l) { last_l[static_cast<size_t>(robot)] = l; }
};

struct State {
  long step = 0;      // steps taken
  double time = 0.0;  // [s] simulated time of `pos`

  // Per robot, N columns or entries, one per id (Scene::robot_count); entries of robots that left keep their
  // last values, those of ids reserved for arrivals are NaN (positions, <l, lambda>) until they enter.
  Eigen::Matrix2Xd pos;               // [m] 2 x N, the controlled points p_i: what the controller steers
  Eigen::Matrix2Xd vel;               // [m/s] 2 x N, last commanded velocity of p_i (v_i or w_i)
  // The bodies (robot_model.hpp): for a unicycle p_i lies `lookahead` ahead of the centre, for the other
  // models it is the centre.
  Eigen::Matrix2Xd centre;            // [m] 2 x N, body centres as Box2D integrated them
  std::vector<double> heading;        // [rad] body headings (0 but for unicycles)
  Eigen::Matrix2Xd body_velocity;     // [m/s] 2 x N, what each body was last driven at
  std::vector<double> turn_rate;      // [rad/s] and turned at
  long wheels_limited = 0;            // robot-steps in which a unicycle's wheels were saturated
  long commands_held = 0;             // robot-steps whose command was above v_max and held to it (a plugin's)
  RobotariumFlags robotarium;         // the testbed's own checks (arena.robotarium_checks)
  Perturbation perturbation;          // noise, latency and dropout (robots.noise, ...), when the scene has them
  std::vector<Curvilinear> coord;     // <l, lambda> of pos
  std::vector<CurveFrame> frame;      // the curve's frame at coord[i].l
  long projected_step = -1;           // the step whose positions coord and frame describe
  std::vector<double> exit_time;      // [s] when l last reached L; NaN before
  std::vector<double> exits;          // [s] every exit through C(L), in time order (a recycled robot: one a lap)
  std::vector<int> active;            // robots in the tube, increasing index
  std::vector<unsigned char> in_tube; // per robot: 1 while in the tube (the same robots as `active`)
  std::vector<unsigned char> left;    // per robot: 1 once it left through C(L) for good (not recycled)
  InflowState inflow;                 // arrivals, the entrance's queue, laps (robots.inflow, robots.recycle)
  SectionCounts section_counts;       // crossings of output.sections

  // Density snapshot of this step (columns of active robots are valid).
  OccupiedRegion occupied;            // R_O the controller saw, at the step's start (occupied_now: at its end)
  // occupied_now's cache: R_O of the positions at the end of step `step`, computed once for whoever reads it.
  mutable struct {
    long step = -1;
    OccupiedRegion region;
    std::vector<double> l;
  } occupied_at_end;
  std::vector<double> rho_hat;        // [1/m^2]
  std::vector<double> rho_d;          // [1/m^2] the desired density at p_i (0 outside R_O)
  Eigen::Matrix2Xd grad_rho_hat;      // [1/m^3] 2 x N
  Eigen::Matrix2Xd grad_rho_d;        // [1/m^3] 2 x N
  Eigen::Matrix2Xd u1, u2, u3;        // [m/s] 2 x N, line following, avoidance, tube keeping (model.md section 5)
  Eigen::Matrix2Xd u123;              // [m/s] 2 x N, safe navigation term u1 + u2 + u3
  Eigen::Matrix2Xd u4;                // [m/s] 2 x N, scaled distribution regulation term
  // The controller behind the seam (controllers/controller_factory.hpp) and what crosses it each step, one
  // slot per robot in the tube.
  std::unique_ptr<api::Controller> controller;
  api::Needs controller_needs;
  std::vector<api::RobotInput> control_in;
  std::vector<api::Vector> control_command, control_u4;
  std::vector<api::Estimate> control_estimate;
  // A controller that estimates: what each robot believes (NaN before its first step; robots that left keep
  // their last), the links it used this step, the communication graph's components over the robots in the
  // tube, and the step they describe.
  std::vector<api::Estimate> estimate;
  std::vector<std::pair<int, int>> links;
  int graph_components = 0;
  long estimate_step = -1;
  // The safety filter's work (filter_commands): per robot, this step, whether it changed the command and
  // by how much; over the run and since the last metrics row, what metrics.csv and summary.json count.
  std::vector<char> filtered;             // 1: the command broke a barrier condition and was replaced
  std::vector<double> filter_change;      // [m/s] |filtered - commanded|
  std::vector<char> filter_infeasible;    // 1: no velocity met every condition (the relaxation rule chose)
  std::vector<double> filter_relaxation;  // [m/s] how far the relaxation rule lowered the bounds
  struct FilterTotals {
    long robot_steps = 0;       // robot-steps whose command was replaced
    long steps = 0;             // steps with at least one
    long infeasible = 0;        // robot-steps with no feasible velocity
    double max_change = 0.0;    // [m/s]
    double max_relaxation = 0.0;  // [m/s]
    long max_robots = 0;        // the most robots filtered in one step
  } filter_totals, filter_since_row;
  struct FilterScratch {  // one per thread, kept so that the filter does not allocate once warm
    std::vector<HalfPlane> planes;
    std::vector<Walls::Piece> pieces;
  };
  std::vector<FilterScratch> filter_scratch;
  NeighborGrid grid;                  // over `pos` of the active robots, cells of r_s + r_a
  NeighborGrid density_grid;          // the same robots, cells of half the KDE's cutoff radius

  // Safety, counted independently by Box2D: every contact's begin and end, in Box2D's order, as far as
  // they have not yet streamed to contacts.csv (RunFiles::drain), and what the summary needs of them all.
  std::vector<ContactEvent> contact_events;
  ContactTotals contact_totals;
  long contacts_robot_robot = 0;  // contacts begun
  long contacts_robot_wall = 0;
  // The controller's envelope and stalls, watched every step (safety.hpp).
  SafetyWatch envelope;
  StallWatch stalls;
  std::vector<char> breaching;  // per robot: inside the envelope (not within the margin only) this step

  // This step's distances over the robots in the tube (measure_distances), which its metrics row reads.
  struct Distances {
    double nearest_sum = 0.0;       // [m] sum of each robot's distance to its nearest neighbour
    double nearest_min = std::numeric_limits<double>::infinity();  // [m]
    double wall_min = std::numeric_limits<double>::infinity();     // [m] Euclidean, or d_t if smaller
    long step = -1;                 // the step they describe
  } distances;
  long row_step = -1;  // the step of the last metrics row (MetricsRows)

  // Running minima over every step and every robot in the tube.
  double min_robot_distance = std::numeric_limits<double>::infinity();  // [m] centre to centre
  double min_wall_distance = std::numeric_limits<double>::infinity();   // [m] centre to wall curves
  double min_section_wall_distance = std::numeric_limits<double>::infinity();  // [m] d_t, along C(l)
  // The same over the steps after t = 0 only: the placement's minima can hide the run's own.
  struct Minima {
    double robot = std::numeric_limits<double>::infinity(), wall = robot, section_wall = robot;
  } minima_after_start;

  // A runtime fault (docs/reliability.md): a robot's state became non-finite. The run stops at the step it happened.
  struct Fault {
    bool raised = false;
    long step = 0;
    int robot = -1;
    std::string stage;  // "projection", "density", "control" or "physics"
    std::string what;
  } fault;

  MetricsTotals metrics_totals;  // over every row
  std::unique_ptr<PhysicsWorld> physics;
  int threads = 1;               // resolved from scene.simulation.threads
  bool observation_pending = false;  // step_overlapped left this step's metrics and safety watch to do

  // Wall time spent in each stage so far [s] (tubeswarm bench reports it).
  struct StageSeconds {
    double projection = 0.0, density = 0.0, control = 0.0, filter = 0.0, physics = 0.0, contacts = 0.0, metrics = 0.0,
           safety = 0.0;
  } stage_seconds;

  // Scratch, kept between steps so that the hot path does not allocate.
  std::vector<double> scratch_l;        // l of the robots in the tube
  std::vector<double> scratch_error;    // the L2 error's partial sums
  std::vector<double> scratch_density;  // the KDE's per-chunk pair sums
  std::vector<double> scratch_nearest;  // [m] per robot, distance to the nearest other robot
  std::vector<double> scratch_wall;     // [m] per robot, Euclidean distance to the walls, capped (measure_distances)

  int exited() const { return static_cast<int>(exits.size()); }  // exits through C(L), laps counted
  // l of the robots in the tube, in index order, into `out`.
  void active_l(std::vector<double>& out) const {
    out.clear();
    for (int i : active) out.push_back(coord[i].l);
  }
};

}  // namespace tubeswarm
