// The immutable, validated description of one experiment: tube, robots, controller, simulation, output.
// Only the scene loader fills it; every stage of a step reads it as const (style.md 1, 5, 6).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tube.hpp"
#include "walls.hpp"

namespace tubeswarm {

enum class ControllerType {
  FlowAdaptive,  // v_i = sat(u123 + u4, v_max), the paper's controller
  Baseline,      // w_i = sat(u123, v_max), the paper's comparison
};

// How u4 is scaled down to meet the theorem's condition (1), |u4| <= |u123| (docs/safety.md).
enum class U4Scaling {
  Capped,  // c = min(1, c_max |u123| / |u4|), c_max = u4_cap < 1: u4 can never cancel u123
  Exact,   // c = min(1, |u123| / |u4|): condition (1) at its edge, where u4 can cancel u123
  Steps,   // the reference's scan c = 1, 0.95, ..., 0, first c with |c u4| <= |u123|
};

// Which distance to the wall the tube keeping barrier V_t bounds (docs/safety.md).
enum class TubeKeeping {
  Section,    // d_t along the cross-section C(l_i), the paper's u3
  Euclidean,  // the true distance to each wall polyline, the one Box2D's contacts measure
};

struct RobotParams {
  double safety_radius = 0.5;     // r_s [m], also the Box2D disc radius
  double avoidance_radius = 0.7;  // r_a [m], > r_s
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
  TubeKeeping tube_keeping = TubeKeeping::Euclidean;
  U4Scaling u4_scaling = U4Scaling::Capped;
  // c_max of the capped scaling: |u4| <= c_max |u123|, so v_i keeps at least (1 - c_max) / (1 + c_max) of
  // its speed along u123, the barriers' direction (docs/safety.md).
  double u4_cap = 0.7;
  // rho_hat sums the kernels of robots within kde_cutoff bandwidths (0: all robots, the exact sum). What is
  // left out is at most exp(-kde_cutoff^2 / 2) of the kernel mass: 1.3e-14 at the default, below the
  // rounding of the sums, so runs match the exact sum's (docs/performance.md).
  double kde_cutoff = 8.0;
};

struct SimulationParams {
  double dt = 0.01;             // step [s]
  double duration = 30.0;       // [s]
  std::uint64_t seed = 1;       // random placement and anything else random
  int velocity_iterations = 8;  // Box2D solver iterations
  int position_iterations = 3;
  int threads = 0;              // for the per-robot stages; 0: every core. Results do not depend on it.
};

// What the safety record watches besides Box2D (the `safety:` block, docs/safety.md).
struct SafetyParams {
  double margin = 0.05;        // [m] near misses: within this of the envelope (default r_s / 10)
  double stall_speed = 0.1;    // [m/s] below this on average ... (default k1 / 20)
  double stall_seconds = 5.0;  // [s] ... for this long, a robot in the tube has stalled
};

struct OutputParams {
  int every = 10;                 // a metrics row every this many steps
  double amd_window_start = 5.0;  // [s] amd_mean averages AMD over rows with t >= this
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
  int samples = 4;                 // MSAA samples per pixel (1: no anti-aliasing)
  DensityLayer layer = DensityLayer::Density;
  CameraMode camera = CameraMode::Fit;
  bool velocity_arrows = true;
  bool hud = true;                 // text, colour bar and scale bar
  RobotLabels labels = RobotLabels::None;  // ids: each robot's index at its centre (with the HUD's text)
  double density_scale = 0.0;      // [1/m^2] top of the density colour bar; 0: 1.25 x the largest rho_hat at t = 0
  double error_scale = 1.0;        // the error colour bar spans -error_scale .. +error_scale
};

struct Scene {
  std::string name;    // defaults to the file's stem
  std::string source;  // the file it was loaded from
  Tube tube;
  Walls walls;  // p_u and p_d sampled: Box2D chains and wall distances
  RobotParams robots;
  std::vector<Vec2> initial_positions;  // [m] robot centres at t = 0
  std::vector<double> placement_l;      // [m] each robot's l where its placement knows it, else NaN (locate_swarm)
  ControllerParams controller;
  SimulationParams simulation;
  SafetyParams safety;
  OutputParams output;
  RenderParams render;

  int robot_count() const { return static_cast<int>(initial_positions.size()); }
  long total_steps() const;
};

const char* to_string(ControllerType type);
const char* to_string(TubeKeeping keeping);
const char* to_string(U4Scaling scaling);
const char* to_string(DensityLayer layer);
const char* to_string(CameraMode mode);

}  // namespace tubeswarm
