// A simulation stepped from Python (docs/python.md): the run loop (run/run.hpp) advanced n steps at a time
// with the GIL released, its state read through read-only numpy views without copies, its events kept so
// that save() writes what `tubeswarm run` writes. Ctrl-C between steps raises KeyboardInterrupt.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "base/stopwatch.hpp"
#include "engine/scene.hpp"
#include "run/observer.hpp"
#include "python/python_controller.hpp"

namespace tubeswarm::python {

// The run loop's observer that checks Python's signals (KeyboardInterrupt) every kSignalSeconds, taking the
// GIL only then; what PyErr_CheckSignals raised is kept to raise again once the loop has stopped.
class PythonSignals : public RunObserver {
 public:
  bool keep_going(std::vector<Take>& takes) override;
  std::optional<pybind11::error_already_set> raised;  // held with the GIL; thrown by the caller

 private:
  Clock::time_point last_ = Clock::now();
};

// Runs the loop with the GIL released until `until_step`, then raises what stopped it: KeyboardInterrupt,
// or the fault (ControllerError when a Python controller raised, RunFault otherwise).
RunOutcome run_released(std::vector<Take>& takes, const std::vector<RunObserver*>& observers, long until_step,
                        PythonSignals& signals);
void raise_fault(const Scene& scene, const State& state, PythonController* controller, const std::string& wrote);

// The scene, or a copy of it whose controller is `controller`, the caller's Python function, saying so
// (summary.json, describe).
std::shared_ptr<const Scene> controlled_by(const std::shared_ptr<const Scene>& scene, const pybind11::object& controller);

// The Python controller of a scene or a call: `function` if given, else the scene's controller.module.
std::unique_ptr<PythonController> python_controller(const Scene& scene, pybind11::object function,
                                                    pybind11::object density);

class Simulation {
 public:
  Simulation(std::shared_ptr<const Scene> scene, pybind11::object controller, pybind11::object density);
  ~Simulation();

  long step(long n);  // the steps taken (fewer at the end of the duration)
  void close();
  void save(const std::string& dir) const;

  const Scene& scene() const { return *scene_; }
  const State& state() const;  // refuses a closed simulation
  bool done() const;
  bool stepping() const { return stepping_; }
  // A read-only view of the state's memory, kept alive by the view itself.
  pybind11::array view(const char* name) const;
  // The last step's contact events (begins and ends), as a structured array.
  pybind11::array step_contacts() const;
  std::string metrics_csv() const;
  // The controller's inputs for the robots where they are now, the density's if `density` (a probe between
  // steps: what the next step's controller will be given).
  ControllerState controller_input(bool density);

 private:
  class Logs;
  std::shared_ptr<const Scene> scene_;
  std::shared_ptr<std::vector<Take>> takes_;  // one take; the views hold it too
  PythonController* python_ = nullptr;        // the take's controller, if it is Python's
  std::unique_ptr<Logs> logs_;
  PythonSignals signals_;
  double wall_ = 0.0;
  bool stepping_ = false;  // inside step(): its controller may call back, but not step, close, save or probe
  void refuse_while_stepping(const char* what) const;
  void make_views();
  std::vector<std::pair<std::string, pybind11::array>> views_;  // made once, before any step
};

void bind_simulation(pybind11::module_& m);

}  // namespace tubeswarm::python
