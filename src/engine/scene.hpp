// The immutable, validated description of one experiment: tube, robots, controller, simulation, output.
// Only the scene loader fills it; every stage of a step reads it as const (docs/architecture.md).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "tube/tube.hpp"
#include "tube/walls.hpp"

namespace tubeswarm {

enum class ControllerType {
  FlowAdaptive,  // v_i = sat(u123 + u4, v_max), the paper's controller
  Baseline,      // w_i = sat(u123, v_max), the paper's comparison
  Decentralized, // v_i from each robot's own estimates of rho_hat and R_O (local sensing, messages)
  Plugin,        // a user's controller from a shared library (controller_api.hpp)
  Python,        // a user's controller in Python: runs from the Python module only (docs/python.md)
};

// The controllers' names in scenes and on the command line, one table: to_string, the loader's choice
// and --controller all read it.
struct ControllerName {
  ControllerType type;
  const char* name;
};
inline constexpr ControllerName kControllerNames[] = {{ControllerType::FlowAdaptive, "flow_adaptive"},
                                                      {ControllerType::Baseline, "baseline"},
                                                      {ControllerType::Decentralized, "decentralized"},
                                                      {ControllerType::Plugin, "plugin"},
                                                      {ControllerType::Python, "python"}};
std::vector<std::string> controller_names();
// The controller of that name, if there is one.
std::optional<ControllerType> controller_type(const std::string& name);

class PluginLibrary;  // controllers/plugin.hpp

// How u4 is scaled down to meet the theorem's condition (1), |u4| <= |u123| (docs/safety.md).
enum class U4Scaling {
  Capped,  // c = min(1, c_max |u123| / |u4|), c_max = u4_cap < 1: u4 can never cancel u123
  Exact,   // c = min(1, |u123| / |u4|): condition (1) at its edge, where u4 can cancel u123
  Steps,   // the reference's scan c = 1, 0.95, ..., 0, first c with |c u4| <= |u123|
};

// How rho_hat and its gradient at the robots are summed (model.md section 4; docs/performance.md gives the
// bounds against the exact sum and the ensembles that compare them).
enum class KdeMethod {
  Exact,   // every pair's kernel, in double precision
  Cutoff,  // the pairs within kde_cutoff bandwidths, in double precision
  Fast,    // the same pairs four at a time, exp by a polynomial: each kernel within 4e-13 of exp's
};

// Which distance to the wall the tube keeping barrier V_t bounds (docs/safety.md).
enum class TubeKeeping {
  Section,    // d_t along the cross-section C(l_i), the paper's u3
  Euclidean,  // the true distance to each wall polyline, the one Box2D's contacts measure
};

// What a robot's body does with the controller's command (robot_model.hpp).
enum class RobotModel {
  SingleIntegrator,  // a holonomic disc moving at the commanded velocity: the paper's model
  Unicycle,          // a differential-drive robot steered through a point `lookahead` ahead of its centre
  DoubleIntegrator,  // the commanded velocity tracked with an acceleration of at most max_acceleration
};

// How wheel speeds over max_wheel_speed are brought within it.
enum class WheelSaturation {
  Scale,  // both wheels by one factor: the turn ratio v / omega is kept
  Clip,   // each wheel on its own, as the Robotarium does: the turn ratio changes
};

struct RobotParams {
  double safety_radius = 0.5;     // r_s [m], the radius the controller keeps clear
  double avoidance_radius = 0.7;  // r_a [m], > r_s
  double body_radius = 0.5;       // [m] the disc Box2D collides: r_s unless the scene says otherwise
  RobotModel model = RobotModel::SingleIntegrator;
  // unicycle: the GRITSbot's figures by default (../shared/docs/robotarium.md).
  double lookahead = 0.05;        // d [m]: the controlled point p = c + d (cos theta, sin theta)
  double wheel_radius = 0.016;    // r [m]
  double axle_length = 0.105;     // L [m]
  double max_wheel_speed = 12.5;  // [rad/s] per wheel
  double max_speed = 0.2;         // [m/s] |v| of the centre
  double max_turn_rate = 3.64;    // [rad/s] |omega|
  WheelSaturation wheel_saturation = WheelSaturation::Scale;
  // double_integrator
  double max_acceleration = 1.0;  // [m/s^2]
  // Perturbations, seeded from simulation.seed (perturbation.hpp); all off by default.
  double velocity_noise = 0.0;    // [m/s] sigma of Gaussian noise on each component of the executed velocity
  double position_noise = 0.0;    // [m] sigma of Gaussian noise on each component of the positions the controller sees
  int latency_steps = 0;          // the controller acts on the positions of this many steps ago
  double dropout = 0.0;           // probability per robot and step that it keeps its last command
};

struct ControllerParams {
  ControllerType type = ControllerType::FlowAdaptive;
  double k1 = 2.0;       // line approaching speed [m/s]
  double k2 = 1.0;       // robot avoidance gain
  double k3 = 1.0;       // tube keeping gain
  double k4 = 4.0;       // alpha, distribution regulation gain [m^2/s]
  double h = 2.0;        // KDE bandwidth [m]
  double eps_m = 1e-6;   // robot avoidance barrier offset
  double eps_s = 1e-6;   // saturation arc radius
  double eps_t = 1e-6;   // tube keeping barrier offset
  double v_max = 3.0;    // speed limit [m/s]
  TubeKeeping tube_keeping = TubeKeeping::Section;  // the paper's u3; the safety filter keeps d_w
  U4Scaling u4_scaling = U4Scaling::Capped;
  // c_max of the capped scaling: |u4| <= c_max |u123|, so v_i keeps at least (1 - c_max) / (1 + c_max) of
  // its speed along u123, the barriers' direction (docs/safety.md).
  double u4_cap = 0.7;
  // rho_hat sums the kernels of robots within kde_cutoff bandwidths (0: all robots, the exact sum, and then
  // kde_method is Exact). What is left out is at most exp(-kde_cutoff^2 / 2) of the kernel mass: 1.3e-14
  // at the default, below the rounding of the sums (docs/performance.md). Fast by default: its ensembles are
  // the exact sum's and its density stage takes half the cutoff's time (docs/performance.md); the loader
  // takes Cutoff beyond kFastCutoffLimit.
  KdeMethod kde_method = KdeMethod::Fast;
  double kde_cutoff = 8.0;
  // decentralized (docs/decentralized.md): what each robot senses and hears.
  double sensing_radius = 0.0;   // [m] neighbours' positions within this (the loader resolves 0 to 4 h)
  double comm_radius = 0.0;      // [m] messages reach robots within this (0: 4 h)
  int hop_steps = 1;             // steps a message takes per hop (0: the whole component within the step)
  double message_loss = 0.0;     // probability that one message, one way, is lost (seeded)
  bool known_n = false;          // N given a priori, else counted from the reports
  double report_lifetime = 0.5;  // [s] a report older than this (and than a step) is forgotten: out of reach, or gone
  // plugin
  std::string plugin_path;                                   // as resolved from the scene's folder
  std::shared_ptr<const PluginLibrary> plugin;               // loaded and checked by the scene loader
  std::vector<std::pair<std::string, double>> plugin_params;  // controller.params, in the scene's order
  // python: the file of the controller's function and its name (the Python module imports and calls it)
  std::string python_module;                                 // as resolved from the scene's folder
  std::string python_function = "control";
};

struct SimulationParams {
  double dt = 0.01;             // step [s]
  double duration = 30.0;       // [s]
  std::uint64_t seed = 1;       // random placement and anything else random
  int velocity_iterations = 8;  // Box2D solver iterations
  int position_iterations = 3;
  int threads = 0;              // for the per-robot stages; 0: every core. Results do not depend on it.
  bool until_all_exited = false;  // end the run when the last robot has left (duration is then the cap)
};

// What stands between the controller's command and the robot model (docs/safety.md, "The safety filter").
enum class SafetyFilter {
  None,                // the command as the controller gave it
  BarrierCertificate,  // the nearest velocity that keeps every discrete barrier condition (safety_filter.hpp)
};

// What the safety record watches besides Box2D, and the filter (the `safety:` block, docs/safety.md).
struct SafetyParams {
  SafetyFilter filter = SafetyFilter::BarrierCertificate;
  // [1/s] gamma = barrier_rate dt (at most 1): h may shrink by at most this share of itself per second
  // towards 0, so a robot slows as it nears the envelope rather than stopping at it.
  double barrier_rate = 50.0;
  double gamma(double dt) const { return barrier_rate * dt < 1.0 ? barrier_rate * dt : 1.0; }
  double margin = 0.05;        // [m] near misses: within this of the envelope (default r_s / 10)
  double stall_speed = 0.1;    // [m/s] below this on average ... (default k1 / 20)
  double stall_seconds = 5.0;  // [s] ... for this long, a robot in the tube has stalled
};

// The floor a testbed gives the tube (the `arena:` block): its edges are Box2D walls, and with
// robotarium_checks the Robotarium's own flags are counted (../shared/docs/robotarium.md).
struct ArenaParams {
  bool present = false;
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  // [m] corners
  bool robotarium_checks = false;
  double check_ahead = 0.025;      // [m] the checked points lie this far ahead of the centres ...
  double check_distance = 0.135;   // [m] ... and collide when closer than this
};

struct OutputParams {
  int every = 10;                 // a metrics row every this many steps
  double amd_window_start = 5.0;  // [s] amd_mean averages AMD over rows with t >= this
  bool trajectories = false;      // also trajectories.h5, every robot at every output step (HDF5)
  double exit_rate_window = 5.0;  // [s] metrics.csv's exit_rate counts the exits of this last window
  // Cross-sections C(l) whose flux, density and speed are measured (docs/traffic.md), increasing l.
  std::vector<double> sections;   // [m]
  double section_length = 2.0;    // [m] density and speed count the robots within half this of C(l) (loader: 4 r_s)
  double measure_from = 0.0;      // [s] summary.json's flow figures are over t >= this: the warm-up is left out
};

// Robots that arrive while the run goes on (robots.inflow, robots.recycle; docs/traffic.md). They take the
// ids after the placed robots', reserved up front, and wait out of the world until a slot on the spawn
// line C(at) is free: views and trajectories.h5 keep one column per id.
enum class Arrivals {
  Regular,  // one each time the rate's integral passes a whole number
  Poisson,  // exponential gaps of the rate (thinned where a schedule lowers it), seeded from simulation.seed
};
enum class WhenBlocked {
  Defer,   // an arrival that finds every slot taken waits, in arrival order, and is counted
  Refuse,  // it never enters, and is counted
};
struct InflowParams {
  bool arrivals_on = false;           // robots.inflow given
  bool recycle = false;               // an exited robot re-enters at the entrance, its id kept, its laps counted
  // Piecewise-constant rate: (from [s], rate [robots/s]), `from` increasing from 0.
  std::vector<std::pair<double, double>> schedule;
  Arrivals arrivals = Arrivals::Regular;
  double until = 0.0;                 // [s] no arrivals after this (the loader: the duration)
  WhenBlocked when_blocked = WhenBlocked::Defer;
  double at = 0.0;                    // [m] l of the spawn line
  std::vector<double> slots;          // [m] lambda of each slot on C(at), apart by `clearance`
  double clearance = 0.0;             // [m] a slot is free with every robot in the tube's centre at least this far
  int capacity = 0;                   // ids reserved for arrivals
  double peak_rate = 0.0;             // [robots/s] the schedule's largest (Poisson thinning)
  bool on() const { return arrivals_on || recycle; }
  double rate_at(double t) const;     // [robots/s] 0 outside [0, until]
  double rate_integral(double a, double b) const;  // [robots] the rate's integral over [a, b], within [0, until]
};

// What a rendered frame shows under the robots (the `render:` block, docs/scene-format.md).
enum class DensityLayer {
  Density,  // the KDE rho_hat over the tube
  Error,    // (rho_hat - rho_d) / rho_d over the occupied region R_O (the paper's Fig. E2-30)
  None,
};

enum class CameraMode {
  Fit,     // the whole tube, fixed
  Follow,  // the occupied region R_O, eased from frame to frame
};

enum class RobotLabels { None, Ids };

struct RenderParams {
  int width = 1280, height = 720;  // [px], even (H.264 in yuv420p)
  int fps = 30;                    // frames per simulated second
  int samples = 1;                 // MSAA samples per pixel (1: the shaders anti-alias edges themselves)
  DensityLayer layer = DensityLayer::Density;
  CameraMode camera = CameraMode::Fit;
  bool velocity_arrows = true;
  bool hud = true;                 // text, colour bar and scale bar
  RobotLabels labels = RobotLabels::None;  // ids: each robot's index at its centre (with the HUD's text)
  double density_scale = 0.0;      // [1/m^2] top of the density colour bar; 0: 1.25 x the largest rho_hat at t = 0
  double error_scale = 1.0;        // the error colour bar spans -error_scale .. +error_scale
  bool graph = false;              // the controller's communication links (decentralized)
  bool estimates = false;          // robots filled by their own rho_hat estimate, on the density colour bar
};

struct Scene {
  std::string name;    // defaults to the file's stem
  std::string source;  // the file it was loaded from
  std::string text;    // that file's YAML text, as read
  std::vector<std::string> overrides;  // the --set PATH=VALUE applied over it
  Tube tube;
  Walls walls;  // p_u and p_d sampled: Box2D chains and wall distances
  RobotParams robots;
  std::vector<Vec2> initial_positions;  // [m] robot centres at t = 0
  std::vector<double> placement_l;      // [m] each robot's l where its placement knows it, else NaN (locate_swarm)
  std::vector<double> initial_headings; // [rad] a turning robot's heading at t = 0 where its placement gives one,
                                        // else NaN or absent: along the curve's tangent (initial_state)
  std::vector<TubeLocation> initial_locations;  // each robot's <l, lambda> and frame at t = 0, located once by the
                                                // loader (empty in a scene built by hand: see located_swarm)
  // Per robots.placement entry: whether simulation.seed moves its robots (random without a seed of its own,
  // or jittered). A sweep jitters the others so that its repetitions differ.
  std::vector<bool> placement_follows_seed;
  ControllerParams controller;
  SimulationParams simulation;
  SafetyParams safety;
  ArenaParams arena;
  OutputParams output;
  RenderParams render;
  InflowParams inflow;

  // Every id the run may use: the placed robots, then those reserved for arrivals.
  int robot_count() const { return placed_count() + inflow.capacity; }
  int placed_count() const { return static_cast<int>(initial_positions.size()); }
  long total_steps() const;
};

const char* to_string(ControllerType type);
const char* to_string(WheelSaturation saturation);
const char* to_string(TubeKeeping keeping);
const char* to_string(U4Scaling scaling);
const char* to_string(KdeMethod method);
const char* to_string(SafetyFilter filter);
const char* to_string(DensityLayer layer);
const char* to_string(CameraMode mode);

}  // namespace tubeswarm
