#include "python/python_controller.hpp"

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <pybind11/numpy.h>

#include "engine/controllers/controller_factory.hpp"

namespace py = pybind11;

namespace tubeswarm::python {

namespace {

// The ControllerConfig a plugin gets, as a dict: gains, radii, the tube, the step, controller.params.
py::dict config_of(const Scene& s) {
  const ControllerParams& c = s.controller;
  py::dict config;
  config["k1"] = c.k1;
  config["k2"] = c.k2;
  config["k3"] = c.k3;
  config["k4"] = c.k4;
  config["h"] = c.h;
  config["v_max"] = c.v_max;
  config["eps_s"] = c.eps_s;
  config["safety_radius"] = s.robots.safety_radius;
  config["avoidance_radius"] = s.robots.avoidance_radius;
  config["tube_length"] = s.tube.length();
  config["tube_closed"] = s.tube.closed();
  config["dt"] = s.simulation.dt;
  config["seed"] = s.simulation.seed;
  config["robot_count"] = s.robot_count();
  py::dict params;
  for (const auto& [name, value] : c.plugin_params) params[py::str(name)] = value;
  config["params"] = params;
  return config;
}

// The field `name` of the step's robots, an N or N x 2 view of the structured array.
py::object field(const ControllerState& s, const char* name) { return s.robots[py::str(name)]; }

}  // namespace

py::dtype structured_dtype(const std::vector<Field>& fields, size_t itemsize) {
  py::list names, formats, offsets;
  for (const Field& f : fields) {
    names.append(f.name);
    formats.append(f.format);
    offsets.append(f.offset);
  }
  py::dict spec;
  spec["names"] = names;
  spec["formats"] = formats;
  spec["offsets"] = offsets;
  spec["itemsize"] = itemsize;
  return py::dtype::from_args(spec);
}

py::dtype robot_input_dtype() {
  using api::RobotInput;
  return structured_dtype({{"id", "<i4", offsetof(RobotInput, id)},
                           {"p", "(2,)<f8", offsetof(RobotInput, p)},
                           {"l", "<f8", offsetof(RobotInput, l)},
                           {"lambda", "<f8", offsetof(RobotInput, lambda)},
                           {"tangent", "(2,)<f8", offsetof(RobotInput, tangent)},
                           {"normal", "(2,)<f8", offsetof(RobotInput, normal)},
                           {"curvature", "<f8", offsetof(RobotInput, curvature)},
                           {"u_line", "(2,)<f8", offsetof(RobotInput, u_line)},
                           {"u_avoid", "(2,)<f8", offsetof(RobotInput, u_avoid)},
                           {"u_keep", "(2,)<f8", offsetof(RobotInput, u_keep)},
                           {"u_safe", "(2,)<f8", offsetof(RobotInput, u_safe)},
                           {"last_command", "(2,)<f8", offsetof(RobotInput, last_command)},
                           {"rho_hat", "<f8", offsetof(RobotInput, rho_hat)},
                           {"grad_rho_hat", "(2,)<f8", offsetof(RobotInput, grad_rho_hat)},
                           {"grad_rho_d", "(2,)<f8", offsetof(RobotInput, grad_rho_d)}},
                          sizeof(RobotInput));
}

ControllerState controller_state(const api::StepInput& in, const py::dict& config) {
  // Made once and never destroyed: a static Python object would be released after the interpreter is gone.
  static const py::dtype& dtype = *new py::dtype(robot_input_dtype());
  ControllerState state;
  state.step = in.step;
  state.time = in.time;
  state.l_b = in.l_b;
  state.l_f = in.l_f;
  state.area = in.area;
  const auto n = static_cast<py::ssize_t>(in.count);
  state.robots = py::array(dtype, std::vector<py::ssize_t>{n});  // its own copy: whatever f keeps stays valid
  if (n > 0) std::memcpy(state.robots.mutable_data(), in.robots, sizeof(api::RobotInput) * static_cast<size_t>(n));
  state.config = config;
  return state;
}

py::dict controller_config(const Scene& scene) { return config_of(scene); }

BuiltinController::BuiltinController(std::shared_ptr<const Scene> scene)
    : scene_(std::move(scene)), controller_(make_controller(*scene_, 1)) {}

py::array BuiltinController::operator()(const ControllerState& state) {
  const py::dtype dtype = robot_input_dtype();
  if (!state.robots.dtype().equal(dtype) || state.robots.ndim() != 1 || !(state.robots.flags() & py::array::c_style))
    throw py::type_error("expected a ControllerState (a Python controller's argument, or Simulation.controller_input())");
  const auto n = state.robots.shape(0);
  // The controllers index their own per-robot tables by id: ids of this scene, increasing, as a step gives them.
  const auto* robots = static_cast<const api::RobotInput*>(state.robots.data());
  const int count = scene_->robot_count();
  if (n > count) throw py::value_error("the state has " + std::to_string(n) + " robots, the scene " + std::to_string(count));
  for (py::ssize_t k = 0; k < n; ++k)
    if (robots[k].id < 0 || robots[k].id >= count || (k > 0 && robots[k].id <= robots[k - 1].id))
      throw py::value_error("the state's robot ids must be this scene's (0 to " + std::to_string(count - 1) +
                            "), each once, increasing: got " + std::to_string(robots[k].id) + " at " + std::to_string(k));
  api::StepInput in{state.step, state.time, robots, static_cast<int>(n),
                    state.l_b, state.l_f, state.area};
  std::vector<api::Vector> command(static_cast<size_t>(n)), u4(static_cast<size_t>(n));
  std::vector<api::Estimate> estimate(static_cast<size_t>(n));
  api::StepOutput out;
  out.command = command.data();
  out.u4 = u4.data();
  out.estimate = estimate.data();
  out.link = [](void*, int, int) {};
  controller_->control(in, out);
  py::array_t<double> commands(std::vector<py::ssize_t>{n, 2});
  auto c = commands.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < n; ++k) {
    c(k, 0) = command[static_cast<size_t>(k)].x;
    c(k, 1) = command[static_cast<size_t>(k)].y;
  }
  return commands;
}

PythonController::PythonController(py::object function, bool density, const Scene& scene)
    : function_(std::move(function)), config_(config_of(scene)), density_(density) {}

PythonController::~PythonController() {
  py::gil_scoped_acquire gil;  // the objects it holds are Python's
  function_ = py::object();
  config_ = py::dict();
  error_.reset();
}

void PythonController::control(const api::StepInput& in, api::StepOutput& out) {
  // A daemon thread stepping while the interpreter exits: taking the GIL would end the thread mid-step.
  if (_Py_IsFinalizing()) throw std::runtime_error("the Python interpreter is exiting");
  py::gil_scoped_acquire gil;
  const auto n = static_cast<py::ssize_t>(in.count);
  std::string problem;
  try {
    const py::object result = function_(py::cast(controller_state(in, config_)));
    const bool complex = py::isinstance<py::array>(result) && py::reinterpret_borrow<py::array>(result).dtype().kind() == 'c';
    const auto commands = complex ? py::array_t<double, py::array::c_style | py::array::forcecast>()
                                  : py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
    if (complex || !commands || commands.ndim() != 2 || commands.shape(0) != n || commands.shape(1) != 2) {
      const py::object shape = py::hasattr(result, "shape") ? result.attr("shape") : py::object(py::str("no shape"));
      problem = complex ? "the controller returned complex numbers: expected a real array of shape (" +
                              std::to_string(n) + ", 2)"
                        : "the controller returned " + std::string(py::str(py::type::of(result).attr("__name__"))) +
                              " of shape " + std::string(py::repr(shape)) + ", expected an array of shape (" +
                              std::to_string(n) + ", 2): one command (v_x, v_y) per robot in the tube";
      PyErr_Clear();
      error_ = py::module_::import("builtins").attr("ValueError")(problem);
    } else {
      const auto c = commands.unchecked<2>();
      for (py::ssize_t k = 0; k < n; ++k) out.command[k] = {c(k, 0), c(k, 1)};
      return;
    }
  } catch (py::error_already_set& e) {
    problem = std::string(py::str(e.type().attr("__name__"))) + ": " + std::string(py::str(e.value()));
    error_ = e.value();
  }
  throw std::runtime_error(problem);  // a fault of the control stage at this step (compute_control)
}

bool PythonController::interrupted() const {
  return error_ && PyErr_GivenExceptionMatches(error_->ptr(), PyExc_KeyboardInterrupt);
}

std::optional<py::object> PythonController::take_error() {
  std::optional<py::object> e = std::move(error_);
  error_.reset();
  return e;
}

void bind_controller(py::module_& m) {
  py::class_<BuiltinController>(m, "BuiltinController",
                                "One of tubeswarm's own controllers, called from Python: c(state) -> N x 2 commands")
      .def("__call__", &BuiltinController::operator(), py::arg("state"))
      .def_property_readonly("needs_density", [](const BuiltinController& c) { return c.needs().density; });
  m.def("_builtin_controller", [](const SceneHandle& scene, const std::string& name) {
    const std::optional<ControllerType> type = controller_type(name);
    if (!type || *type == ControllerType::Python || *type == ControllerType::Plugin)
      throw py::value_error("expected flow_adaptive, baseline or decentralized, got " + name);
    auto copy = std::make_shared<Scene>(*scene.scene);
    copy->controller.type = *type;
    return std::make_unique<BuiltinController>(copy);
  });
  py::class_<ControllerState>(m, "ControllerState",
                              "What a Python controller receives each step: the robots in the tube (by increasing "
                              "id) and the step's scalars. Every array is the controller's own copy.")
      .def_readonly("step", &ControllerState::step, "steps taken before this one")
      .def_readonly("time", &ControllerState::time, "[s]")
      .def_readonly("l_b", &ControllerState::l_b, "[m] the occupied region's back (with density)")
      .def_readonly("l_f", &ControllerState::l_f, "[m] its front")
      .def_readonly("area", &ControllerState::area, "A [m^3], the integral of 2 r_c^2 over R_O")
      .def_readonly("robots", &ControllerState::robots, "the robots as one structured array")
      .def_readonly("config", &ControllerState::config, "gains, radii, the tube, dt, seed, controller.params")
      .def_property_readonly("count", [](const ControllerState& s) { return s.robots.shape(0); })
      .def_property_readonly("id", [](const ControllerState& s) { return field(s, "id"); })
      .def_property_readonly("p", [](const ControllerState& s) { return field(s, "p"); }, "[m] N x 2")
      .def_property_readonly("l", [](const ControllerState& s) { return field(s, "l"); }, "[m]")
      .def_property_readonly("lambda_", [](const ControllerState& s) { return field(s, "lambda"); }, "[m]")
      .def_property_readonly("tangent", [](const ControllerState& s) { return field(s, "tangent"); })
      .def_property_readonly("normal", [](const ControllerState& s) { return field(s, "normal"); })
      .def_property_readonly("curvature", [](const ControllerState& s) { return field(s, "curvature"); }, "[1/m]")
      .def_property_readonly("u_line", [](const ControllerState& s) { return field(s, "u_line"); }, "u1 [m/s]")
      .def_property_readonly("u_avoid", [](const ControllerState& s) { return field(s, "u_avoid"); }, "u2 [m/s]")
      .def_property_readonly("u_keep", [](const ControllerState& s) { return field(s, "u_keep"); }, "u3 [m/s]")
      .def_property_readonly("u_safe", [](const ControllerState& s) { return field(s, "u_safe"); }, "u1+u2+u3 [m/s]")
      .def_property_readonly("last_command", [](const ControllerState& s) { return field(s, "last_command"); })
      .def_property_readonly("rho_hat", [](const ControllerState& s) { return field(s, "rho_hat"); }, "[1/m^2]")
      .def_property_readonly("grad_rho_hat", [](const ControllerState& s) { return field(s, "grad_rho_hat"); })
      .def_property_readonly("grad_rho_d", [](const ControllerState& s) { return field(s, "grad_rho_d"); });
}

}  // namespace tubeswarm::python
