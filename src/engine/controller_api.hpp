// The controller seam (docs/controllers.md): what a controller reads each step, what it returns, and the
// entry point through which `controller.type: plugin` loads one from a shared library. flow_adaptive,
// baseline and decentralized are built in behind it; a user's controller is compiled against this header
// alone (standard C++ only, no other header of tubeswarm's), with the same compiler, and must be
// deterministic: the same inputs, in the same order, give the same commands, on any thread count.
#pragma once

#include <cstddef>
#include <cstring>

namespace tubeswarm::api {

// Raised whenever a type below changes; a plugin built for another version is refused at load.
inline constexpr int kControllerApiVersion = 1;

struct Vector {
  double x = 0.0, y = 0.0;
};

// The scene's controller block and the run's constants, once, when the controller is created.
struct ControllerConfig {
  double k1 = 0, k2 = 0, k3 = 0, k4 = 0;  // gains (k4 = alpha [m^2/s])
  double h = 0;                           // [m] KDE bandwidth
  double v_max = 0;                       // [m/s]
  double eps_s = 0;                       // saturation arc radius
  double safety_radius = 0, avoidance_radius = 0;  // r_s, r_a [m]
  double tube_length = 0;                 // L [m]
  bool tube_closed = false;
  double dt = 0;                          // [s] step
  unsigned long long seed = 0;            // simulation.seed, for a controller that draws random numbers
  int robot_count = 0;                    // N at t = 0
  // controller.params: the plugin's own numbers, by name.
  const char* const* param_names = nullptr;
  const double* param_values = nullptr;
  int param_count = 0;

  // The parameter `name`, or `fallback` when the scene does not give it.
  double param(const char* name, double fallback) const {
    for (int k = 0; k < param_count; ++k)
      if (std::strcmp(param_names[k], name) == 0) return param_values[k];
    return fallback;
  }
};

// One robot in the tube as the controller sees it this step (model.md sections 2-5). The safe-navigation
// terms are the tool's, from the scene's gains and barriers, so that every controller keeps the same
// barriers unless it chooses otherwise.
struct RobotInput {
  int id = 0;                   // the robot's index in the scene, fixed for the run
  Vector p;                     // [m] the controlled point p_i
  double l = 0, lambda = 0;     // [m] its curvilinear coordinates <l, lambda>
  Vector tangent, normal;       // the curve's frame at l
  double curvature = 0;         // [1/m] kappa(l), positive when the curve turns towards the normal
  Vector u_line, u_avoid, u_keep;  // [m/s] u1, u2 (neighbours within r_s + r_a), u3
  Vector u_safe;                // [m/s] u123 = u1 + u2 + u3, summed in that order
  Vector last_command;          // [m/s] its command of the step before
  // The centralized density at p_i (model.md section 4) and the desired density's gradient over R_O:
  // zero unless needs().density.
  double rho_hat = 0;           // [1/m^2]
  Vector grad_rho_hat, grad_rho_d;  // [1/m^3]
};

struct StepInput {
  long step = 0;                   // steps taken before this one
  double time = 0;                 // [s]
  const RobotInput* robots = nullptr;  // the robots in the tube, by increasing id
  int count = 0;
  double l_b = 0, l_f = 0, area = 0;   // R_O = [l_b, l_f] and A [m^3], centralized (with needs().density)
};

// What one robot believes of the swarm, for a controller that estimates (needs().estimates): the tool
// writes it to metrics.csv against the centralized values, and the renderer colours robots by rho_hat.
struct Estimate {
  double l_b = 0, l_f = 0;  // [m] the occupied region's ends
  double rho_hat = 0;       // [1/m^2] the density at p_i
  double n = 0;             // the number of robots in the tube
};

// Where the controller writes, one slot per robots[k].
struct StepOutput {
  Vector* command = nullptr;    // [m/s] required: the velocity of p_i (v_i), at most v_max long
  Vector* u4 = nullptr;         // [m/s] the density term within it, if any (preset to zero)
  Estimate* estimate = nullptr;  // with needs().estimates
  // The communication links this step used, as pairs of ids (with needs().estimates): metrics count the
  // graph's components from them, and `render.graph` draws them.
  void (*link)(void* sink, int a, int b) = nullptr;
  void* sink = nullptr;
};

struct Needs {
  bool density = false;    // the tool computes rho_hat, its gradient and grad rho_d for RobotInput
  bool estimates = false;  // the controller fills StepOutput::estimate and reports its links
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual Needs needs() const = 0;
  // Every robot's command for this step. Called once per step, on one thread.
  virtual void control(const StepInput& in, StepOutput& out) = 0;
};

// A plugin's one exported symbol, kPluginEntry, returns this (extern "C", so that its name is plain).
struct ControllerPlugin {
  int api_version = 0;          // kControllerApiVersion of the header it was built with
  const char* name = nullptr;   // for messages and summary.json
  // A new controller for `config`, or nullptr with a reason in `error` (at most error_size bytes, with the
  // terminating zero): refused parameters, say.
  Controller* (*create)(const ControllerConfig& config, char* error, std::size_t error_size) = nullptr;
  void (*destroy)(Controller* controller) = nullptr;
};

inline constexpr const char* kPluginEntry = "tubeswarm_controller_plugin";
using PluginEntryFunction = const ControllerPlugin* (*)();

}  // namespace tubeswarm::api
