// A controller written in Python (controller.type: python, or Simulation(scene, controller=f)): each step
// it hands f the robots in the tube, the fields of api::RobotInput as numpy arrays of a copy made for that
// step (so that nothing f keeps can dangle), and reads back an N x 2 array of commands. The step runs with
// the GIL released; the controller takes it for f alone.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "engine/controller_api.hpp"
#include "engine/scene.hpp"

namespace tubeswarm::python {

class PythonController final : public api::Controller {
 public:
  // `function` is called as function(state) -> commands; `density`: whether it reads rho_hat and the
  // gradients (the KDE then runs each step, as for the flow-adaptive law).
  PythonController(pybind11::object function, bool density, const Scene& scene);
  ~PythonController() override;
  api::Needs needs() const override { return {density_, false}; }
  void control(const api::StepInput& in, api::StepOutput& out) override;

  // What f raised (or what was wrong with its answer), the step it happened at: raised again to the
  // caller once the step has stopped. Taken with the GIL held.
  std::optional<pybind11::object> take_error();
  bool interrupted() const;  // what f raised was KeyboardInterrupt (Ctrl-C while it ran)

 private:
  pybind11::object function_;
  pybind11::dict config_;
  bool density_;
  std::optional<pybind11::object> error_;
};

// A numpy structured dtype of a C++ struct: each field's name, numpy format ("<f8", "(2,)<f8") and offset.
struct Field {
  const char* name;
  const char* format;
  size_t offset;
};
pybind11::dtype structured_dtype(const std::vector<Field>& fields, size_t itemsize);

// The numpy dtype of api::RobotInput, field for field at its offsets.
pybind11::dtype robot_input_dtype();

// What f receives: the step's scalars, `robots` (a structured array of the robots in the tube) and its
// fields as attributes (p, l, lambda_, tangent, ... as N x 2 or N arrays), `config`.
struct ControllerState {
  long step = 0;
  double time = 0.0;
  double l_b = 0.0, l_f = 0.0, area = 0.0;
  pybind11::array robots;
  pybind11::dict config;
};

// The ControllerState of a step's input (a copy), and the config dict every Python controller sees.
ControllerState controller_state(const api::StepInput& in, const pybind11::dict& config);
pybind11::dict controller_config(const Scene& scene);

// A loaded scene, as Python holds it: immutable, shared by the simulations and runs made of it.
struct SceneHandle {
  std::shared_ptr<const Scene> scene;
};

// tubeswarm.builtin_controller(scene, name): a built-in controller (flow_adaptive, baseline, decentralized)
// applied to a ControllerState, whose robots array has api::RobotInput's layout: read without a copy.
class BuiltinController {
 public:
  explicit BuiltinController(std::shared_ptr<const Scene> scene);
  pybind11::array operator()(const ControllerState& state);
  api::Needs needs() const { return controller_->needs(); }

 private:
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<api::Controller> controller_;
};

void bind_controller(pybind11::module_& m);

}  // namespace tubeswarm::python
