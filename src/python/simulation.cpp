#include "python/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "base/file_system.hpp"
#include "engine/simulation.hpp"
#include "run/csv_tables.hpp"
#include "run/metrics_rows.hpp"
#include "run/output.hpp"
#include "run/run.hpp"

namespace py = pybind11;

namespace tubeswarm::python {

namespace {

constexpr double kSignalSeconds = 0.02;  // how often a step loop looks for Ctrl-C: 50 times a second

py::object module_attr(const char* name) { return py::module_::import("tubeswarm._tubeswarm").attr(name); }

}  // namespace

bool PythonSignals::keep_going(std::vector<Take>&) {
  if (raised) return false;
  if (seconds_since(last_) < kSignalSeconds) return true;
  last_ = Clock::now();
  if (_Py_IsFinalizing()) return false;  // the interpreter is exiting under a daemon thread: stop, take no GIL
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return true;
  raised.emplace();  // fetches KeyboardInterrupt (or what a signal handler raised)
  return false;
}

void raise_fault(const Scene& scene, const State& state, PythonController* controller, const std::string& wrote) {
  const State::Fault& f = state.fault;
  std::optional<py::object> cause = controller ? controller->take_error() : std::nullopt;
  if (cause && PyErr_GivenExceptionMatches(cause->ptr(), PyExc_KeyboardInterrupt)) {
    // Ctrl-C while f ran: the step stopped in its control stage (it cannot be finished: the simulation raises
    // RunFault from then on), and the caller sees KeyboardInterrupt.
    PyErr_SetObject(PyExc_KeyboardInterrupt, cause->ptr());
    throw py::error_already_set();
  }
  const std::string message = scene.source + ": the run stopped at step " + std::to_string(f.step) + " (t = " +
                              std::to_string(static_cast<double>(f.step) * scene.simulation.dt) + " s) in the " +
                              f.stage + " stage: robot " + std::to_string(f.robot) + ": " + f.what + wrote;
  // A Python controller's fault of the control stage is its own: it raised, answered wrongly, or with NaN.
  const bool controllers = cause || (controller && f.stage == "control");
  py::object type = module_attr(controllers ? "ControllerError" : "RunFault");
  py::object error = type(message);
  error.attr("step") = f.step;
  error.attr("time") = static_cast<double>(f.step) * scene.simulation.dt;
  error.attr("robot") = f.robot;
  error.attr("stage") = f.stage;
  if (cause) error.attr("__cause__") = *cause;
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

RunOutcome run_released(std::vector<Take>& takes, const std::vector<RunObserver*>& observers, long until_step,
                        PythonSignals& signals) {
  {
    py::gil_scoped_release release;
    run(takes, observers, until_step);
  }
  if (signals.raised) {
    py::error_already_set raised = std::move(*signals.raised);
    signals.raised.reset();
    throw raised;
  }
  return takes.front().outcome;
}

std::unique_ptr<PythonController> python_controller(const Scene& scene, py::object function, py::object density) {
  if (function.is_none()) {
    if (scene.controller.type != ControllerType::Python || scene.controller.python_module.empty())
      throw py::value_error(scene.source + ": controller.type python without controller.module: pass the "
                            "controller, Simulation(scene, controller=f)");
    // A scene that names Python code is code: the file is imported (run) here, as a plugin is loaded.
    py::module_ util = py::module_::import("importlib.util");
    const std::string path = scene.controller.python_module;
    const std::string name = "tubeswarm_controller_" + std::filesystem::path(path).stem().string();
    py::object spec = util.attr("spec_from_file_location")(name, path);
    if (spec.is_none()) throw py::value_error(path + ": not a Python file (controller.module)");
    py::object module = util.attr("module_from_spec")(spec);
    spec.attr("loader").attr("exec_module")(module);
    if (!py::hasattr(module, scene.controller.python_function.c_str()))
      throw py::value_error(path + " defines no " + scene.controller.python_function + " (controller.function)");
    function = module.attr(scene.controller.python_function.c_str());
  }
  if (!PyCallable_Check(function.ptr()) && py::hasattr(function, "control")) function = function.attr("control");
  if (!PyCallable_Check(function.ptr()))
    throw py::type_error("a controller is a callable f(state) -> N x 2 commands, or an object with control(state)");
  bool wants_density = true;  // the same inputs as the C++ controllers, unless it says it reads no density
  const py::object said = !density.is_none() ? density : py::getattr(function, "needs_density", py::none());
  if (!said.is_none()) {
    if (!py::isinstance<py::bool_>(said))
      throw py::type_error("density (or the controller's needs_density) is True or False, got " + std::string(py::repr(said)));
    wants_density = said.cast<bool>();
  }
  return std::make_unique<PythonController>(function, wants_density, scene);
}

std::shared_ptr<const Scene> controlled_by(const std::shared_ptr<const Scene>& scene, const py::object& controller) {
  if (controller.is_none() || scene->controller.type == ControllerType::Python) return scene;
  auto copy = std::make_shared<Scene>(*scene);
  copy->controller.type = ControllerType::Python;
  copy->controller.python_module.clear();
  const py::object named = py::hasattr(controller, "__qualname__") ? controller : py::object(py::type::of(controller));
  copy->controller.python_function = std::string(py::str(named.attr("__qualname__")));
  return copy;
}

// What a run would have streamed to its files, kept for save(): metrics rows, contact events, closed
// envelope intervals and ended stalls; and where the last step's contact events begin.
class Simulation::Logs : public RunObserver {
 public:
  void recorded(size_t, const MetricsRow& row) override { rows.push_back(row); }
  void stepped(std::vector<Take>& takes) override { keep(takes.front().state); }
  void keep(State& s) {
    step_contacts_from = contacts.size();
    contacts.insert(contacts.end(), s.contact_events.begin(), s.contact_events.end());
    s.contact_events.clear();
    if (s.envelope.closed_count() > 0)
      for (EnvelopeEvent& e : s.envelope.take_closed()) closed.push_back(e);
    if (s.stalls.ended_count() > 0)
      for (Stall& e : s.stalls.take_ended()) ended.push_back(e);
  }
  std::vector<MetricsRow> rows;
  std::vector<ContactEvent> contacts;
  size_t step_contacts_from = 0;
  std::vector<EnvelopeEvent> closed;
  std::vector<Stall> ended;
};

Simulation::Simulation(std::shared_ptr<const Scene> scene, py::object controller, py::object density)
    : scene_(std::move(scene)), takes_(std::make_shared<std::vector<Take>>(1)), logs_(std::make_unique<Logs>()) {
  scene_ = controlled_by(scene_, controller);
  std::unique_ptr<PythonController> python;
  if (scene_->controller.type == ControllerType::Python) {
    python = python_controller(*scene_, controller, density);
    python_ = python.get();
  }
  Take& take = takes_->front();
  take.scene = scene_.get();
  take.label = to_string(scene_->controller.type);
  take.state = initial_state(*scene_, std::move(python));
  logs_->keep(take.state);
  if (auto row = MetricsRows::record(*scene_, take.state)) logs_->rows.push_back(*row);  // the row at t = 0
  make_views();
}

Simulation::~Simulation() = default;

const State& Simulation::state() const {
  refuse_while_stepping("reading the simulation");
  if (!takes_) throw std::runtime_error("this simulation is closed");
  return takes_->front().state;
}

bool Simulation::done() const {
  state();
  const Take& t = takes_->front();
  return t.outcome != RunOutcome::Completed || t.state.step >= scene_->total_steps() ||
         (scene_->simulation.until_all_exited && t.state.active.empty());
}

void Simulation::refuse_while_stepping(const char* what) const {
  if (stepping_)
    throw std::runtime_error(std::string(what) + " while this simulation is inside its own step (from its controller, "
                             "or from another thread): the step is not finished; do it after step() returns");
}

long Simulation::step(long n) {
  refuse_while_stepping("step()");
  if (!takes_) throw std::runtime_error("this simulation is closed");
  if (n < 0) throw py::value_error("step(n): n must be at least 0, got " + std::to_string(n));
  Take& take = takes_->front();
  if (take.outcome == RunOutcome::Fault) raise_fault(*scene_, take.state, python_, "");
  const long before = take.state.step;
  MetricsRows rows({logs_.get()});
  const std::vector<RunObserver*> observers = {&rows, logs_.get(), &signals_};
  const Clock::time_point start = Clock::now();
  stepping_ = true;
  struct Stepped {
    bool& flag;
    ~Stepped() { flag = false; }
  } stepped{stepping_};
  try {
    run_released(*takes_, observers, before + std::min(n, scene_->total_steps()), signals_);  // no overflow
  } catch (py::error_already_set&) {
    take.outcome = RunOutcome::Completed;  // Ctrl-C: the simulation stays usable where it stopped
    wall_ += seconds_since(start);
    throw;
  }
  wall_ += seconds_since(start);
  if (take.outcome == RunOutcome::Fault) raise_fault(*scene_, take.state, python_, "");
  return take.state.step - before;
}

void Simulation::close() {
  refuse_while_stepping("close()");
  takes_.reset();  // the state goes with the last view of it
  views_.clear();
}

std::string Simulation::metrics_csv() const {
  state();
  return metrics_columns(state()) + "\n" + metrics_csv_rows(logs_->rows);
}

void Simulation::save(const std::string& dir) const {
  refuse_while_stepping("save()");
  const State& s = state();
  const OutputFolder folder(dir, expected_output_bytes(*scene_));
  namespace fs = std::filesystem;
  std::vector<EnvelopeEvent> intervals = logs_->closed;
  for (const EnvelopeEvent& e : s.envelope.events()) intervals.push_back(e);  // still open
  std::vector<Stall> stalls = logs_->ended;
  for (const Stall& e : s.stalls.stalls()) stalls.push_back(e);              // still going on
  const Take& take = takes_->front();
  const bool completed = take.outcome == RunOutcome::Completed && done();
  write_atomically((fs::path(dir) / "metrics.csv").string(), metrics_csv());
  write_atomically((fs::path(dir) / "contacts.csv").string(), contacts_csv(logs_->contacts));
  write_atomically((fs::path(dir) / "violations.csv").string(), violations_csv(intervals));
  write_atomically((fs::path(dir) / "stalls.csv").string(), stalls_csv(stalls));
  // Last: a summary.json says the files beside it are whole.
  write_atomically((fs::path(dir) / "summary.json").string(), summary_json(*scene_, s, wall_, completed));
}

py::array Simulation::view(const char* name) const {
  if (!takes_) throw std::runtime_error("this simulation is closed");
  for (const auto& [n, v] : views_)
    if (n == name) return v;
  throw std::invalid_argument(std::string("no view ") + name);
}

// Every view, made once before any step: during a step, the control stage swaps the positions with what the
// robots sense (noise, latency), and a view made then would point at the wrong buffer for good.
void Simulation::make_views() {
  const State& s = takes_->front().state;
  const auto count = static_cast<py::ssize_t>(scene_->robot_count());
  const py::ssize_t d = sizeof(double);
  py::capsule keeper(new std::shared_ptr<std::vector<Take>>(takes_),
                     [](void* p) { delete static_cast<std::shared_ptr<std::vector<Take>>*>(p); });
  auto pairs = [&](const Eigen::Matrix2Xd& m) {
    return py::array(py::dtype::of<double>(), {count, py::ssize_t{2}}, {2 * d, d}, m.data(), keeper);
  };
  auto values = [&](const double* first, py::ssize_t stride) {
    return py::array(py::dtype::of<double>(), {count}, {stride}, first, keeper);
  };
  auto flags = [&](const void* first) { return py::array(py::dtype::of<bool>(), {count}, {py::ssize_t{1}}, first, keeper); };
  auto keep = [&](const char* n, py::array a) {
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;  // read-only
    views_.emplace_back(n, std::move(a));
  };
  static_assert(sizeof(bool) == sizeof(unsigned char) && sizeof(char) == 1);
  keep("positions", pairs(s.pos));
  keep("velocities", pairs(s.vel));
  keep("centres", pairs(s.centre));
  keep("body_velocities", pairs(s.body_velocity));
  keep("headings", values(s.heading.data(), d));
  keep("turn_rates", values(s.turn_rate.data(), d));
  keep("l", values(&s.coord.front().l, sizeof(Curvilinear)));
  keep("lambda_", values(&s.coord.front().lambda, sizeof(Curvilinear)));
  keep("rho_hat", values(s.rho_hat.data(), d));
  keep("rho_d", values(s.rho_d.data(), d));
  keep("grad_rho_hat", pairs(s.grad_rho_hat));
  keep("grad_rho_d", pairs(s.grad_rho_d));
  keep("u1", pairs(s.u1));
  keep("u2", pairs(s.u2));
  keep("u3", pairs(s.u3));
  keep("u123", pairs(s.u123));
  keep("u4", pairs(s.u4));
  keep("wall_distances", values(s.scratch_wall.data(), d));
  keep("exit_times", values(s.exit_time.data(), d));
  keep("in_tube", flags(s.in_tube.data()));
  keep("exited", flags(s.left.data()));
  keep("breaching", flags(s.breaching.data()));
  keep("filtered", flags(s.filtered.data()));
  keep("waiting", flags(s.inflow.waiting.data()));  // robots.inflow: ids out of the world (docs/traffic.md)
  keep("laps", py::array(py::dtype::of<int>(), {count}, {py::ssize_t{sizeof(int)}}, s.inflow.laps.data(), keeper));
}

ControllerState Simulation::controller_input(bool density) {
  state();  // refuses a closed or stepping simulation
  State& s = takes_->front().state;
  const api::Needs needs = s.controller_needs;
  s.controller_needs.density = density;  // for this probe only: the next step computes what its controller needs
  project_robots(*scene_, s);
  estimate_density(*scene_, s);
  controller_inputs(*scene_, s);
  s.controller_needs = needs;
  const api::StepInput in{s.step, s.time, s.control_in.data(), static_cast<int>(s.control_in.size()), s.occupied.l_b,
                          s.occupied.l_f, s.occupied.A};
  return controller_state(in, controller_config(*scene_));
}

py::array Simulation::step_contacts() const {
  state();
  struct Row {
    double time;
    long long step;
    char phase[6];   // "begin" or "end"
    char kind[12];   // "robot_robot" or "robot_wall"
    int a, b, wall_side, wall_segment;
    double x, y, depth, impulse;
  };
  const py::dtype dtype = structured_dtype({{"t", "<f8", offsetof(Row, time)},  // contacts.csv's columns
                                            {"step", "<i8", offsetof(Row, step)},
                                            {"event", "S6", offsetof(Row, phase)},
                                            {"kind", "S12", offsetof(Row, kind)},
                                            {"robot", "<i4", offsetof(Row, a)},
                                            {"other", "<i4", offsetof(Row, b)},
                                            {"wall_side", "<i4", offsetof(Row, wall_side)},
                                            {"wall_segment", "<i4", offsetof(Row, wall_segment)},
                                            {"x", "<f8", offsetof(Row, x)},
                                            {"y", "<f8", offsetof(Row, y)},
                                            {"depth", "<f8", offsetof(Row, depth)},
                                            {"impulse", "<f8", offsetof(Row, impulse)}},
                                           sizeof(Row));
  const auto& all = logs_->contacts;
  const size_t from = logs_->step_contacts_from;
  py::array out(dtype, std::vector<py::ssize_t>{static_cast<py::ssize_t>(all.size() - from)});
  Row* rows = static_cast<Row*>(out.mutable_data());
  for (size_t k = from; k < all.size(); ++k) {
    const ContactEvent& e = all[k];
    Row r{};
    r.time = e.time;
    r.step = e.step;
    std::strncpy(r.phase, e.phase == ContactPhase::Begin ? "begin" : "end", sizeof(r.phase));
    std::strncpy(r.kind, e.kind == ContactKind::RobotRobot ? "robot_robot" : "robot_wall", sizeof(r.kind));
    r.a = e.a;
    r.b = e.b;
    r.wall_side = e.wall_side;
    r.wall_segment = e.wall_segment;
    r.x = e.where.x();
    r.y = e.where.y();
    r.depth = e.depth;
    r.impulse = e.impulse;
    rows[k - from] = r;
  }
  return out;
}

void bind_simulation(py::module_& m) {
  py::class_<Simulation> sim(m, "_Simulation");
  sim.def(py::init([](const SceneHandle& scene, py::object controller, py::object density) {
            return std::make_unique<Simulation>(scene.scene, controller, density);
          }),
          py::arg("scene"), py::arg("controller") = py::none(), py::arg("density") = py::none())
      .def("step", &Simulation::step, py::arg("n") = 1)
      .def("close", &Simulation::close)
      .def("save", &Simulation::save, py::arg("dir"))
      .def("view", &Simulation::view, py::arg("name"))
      .def("step_contacts", &Simulation::step_contacts)
      .def("metrics_csv", &Simulation::metrics_csv)
      .def("controller_input", &Simulation::controller_input, py::arg("density") = true)
      .def_property_readonly("done", &Simulation::done)
      .def_property_readonly("stepping", &Simulation::stepping)
      .def_property_readonly("t", [](const Simulation& s) { return s.state().time; })
      .def_property_readonly("steps", [](const Simulation& s) { return s.state().step; })
      .def_property_readonly("active", [](const Simulation& s) { return py::array_t<int>(static_cast<py::ssize_t>(s.state().active.size()), s.state().active.data()); })
      .def_property_readonly("exited_count", [](const Simulation& s) { return s.state().exited(); })
      .def_property_readonly("contacts_robot_robot", [](const Simulation& s) { return s.state().contacts_robot_robot; })
      .def_property_readonly("contacts_robot_wall", [](const Simulation& s) { return s.state().contacts_robot_wall; })
      .def_property_readonly("min_robot_distance", [](const Simulation& s) { return s.state().min_robot_distance; })
      .def_property_readonly("min_wall_distance", [](const Simulation& s) { return s.state().min_wall_distance; })
      .def_property_readonly("wheels_limited", [](const Simulation& s) { return s.state().wheels_limited; })
      .def_property_readonly("robotarium", [](const Simulation& s) {
        const RobotariumFlags& f = s.state().robotarium;
        py::dict d;
        d["collisions"] = f.collisions;
        d["collision_steps"] = f.collision_steps;
        d["outside"] = f.outside;
        d["closest"] = f.closest;
        return d;
      })
      .def_property_readonly("controller", [](const Simulation& s) { return std::string(to_string(s.scene().controller.type)); });
}

}  // namespace tubeswarm::python
