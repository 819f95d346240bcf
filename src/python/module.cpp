// The Python module `tubeswarm._tubeswarm` (docs/python.md): scenes, runs into a folder, simulations
// stepped from Python, Python controllers. python/tubeswarm/ wraps it in the package users import.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <dlfcn.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "engine/simulation.hpp"
#include "base/file_system.hpp"
#include "base/process.hpp"
#include "load/preflight.hpp"
#include "load/scene_error.hpp"
#include "load/scene_loader.hpp"
#include "python/python_controller.hpp"
#include "python/simulation.hpp"
#include "render/renderer_module.hpp"
#include "run/output.hpp"
#include "run/run.hpp"
#include "trajectories/trajectory_module.hpp"

namespace py = pybind11;

namespace tubeswarm::python {

namespace {

// The folder of libtubeswarm_core.so: the executable, the renderer and the trajectory writer are built
// beside it (tools/build.sh).
std::string core_folder() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&load_scene_text), &info) == 0 || info.dli_fname == nullptr)
    throw std::runtime_error("cannot find libtubeswarm_core.so's folder");
  return std::filesystem::path(info.dli_fname).parent_path().string();
}

// SceneError as tubeswarm.SceneError with file, line, column (1-based, as printed), field and message.
void raise_scene_error(const SceneError& e) {
  py::object type = py::module_::import("tubeswarm._tubeswarm").attr("SceneError");
  py::object error = type(std::string(e.what()));
  static const std::regex at(R"(^(.*):([0-9]+):([0-9]+)$)");
  std::smatch m;
  const std::string& location = e.location();
  if (std::regex_match(location, m, at)) {
    error.attr("file") = m[1].str();
    error.attr("line") = std::stol(m[2].str());
    error.attr("column") = std::stol(m[3].str());
  } else {
    error.attr("file") = location;  // a set= override, or the command line
    error.attr("line") = py::none();
    error.attr("column") = py::none();
  }
  error.attr("location") = location;
  error.attr("field") = e.field();
  const std::string what = e.what();
  error.attr("message") = what.substr(std::min(what.size(), location.size() + 2 + (e.field().empty() ? 0 : e.field().size() + 2)));
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

SceneHandle load(const std::string& path, const std::vector<std::pair<std::string, std::string>>& assignments) {
  std::vector<Override> overrides;
  for (const auto& [assignment, named_as] : assignments) overrides.emplace_back(assignment, named_as);
  SceneLimits limits;
  limits.python_controllers = true;
  try {
    return {std::make_shared<const Scene>(load_scene(path, overrides, limits))};
  } catch (const SceneError& e) {
    raise_scene_error(e);
  }
  return {};
}

py::dict preflight_of(const Scene& s) {
  const Preflight p = safety_preflight(s);
  py::dict d;
  d["clearance_ratio"] = p.clearance_ratio;
  d["clearance_l"] = p.clearance_l;
  d["clearance_at"] = py::make_tuple(p.clearance_at.x(), p.clearance_at.y());
  d["clearance_upper"] = p.clearance_upper;
  d["narrowest_radius"] = p.narrowest_radius;
  d["mirrored_pairs"] = p.mirrored_pairs;
  d["warnings"] = p.warnings;
  d["text"] = describe(p, s);
  return d;
}

// What tubeswarm.run and tubeswarm.render share, in the command's order: the scene's controller, the
// trajectory writer, the output folder and its files, the take at t = 0, the observers (files, Ctrl-C,
// trajectories); then finish(): publish, and raise what stopped the run.
struct FolderRun {
  FolderRun(const SceneHandle& handle, const std::string& out, const py::object& controller, const py::object& density)
      : out(out), scene(controlled_by(handle.scene, controller)) {
    std::unique_ptr<PythonController> owned;
    if (scene->controller.type == ControllerType::Python) owned = python_controller(*scene, controller, density);
    python = owned.get();
    const TrajectoryModule* trajectories = scene->output.trajectories ? &load_trajectories(core_folder()) : nullptr;
    folder.emplace(out, expected_output_bytes(*scene));
    files.emplace(out);
    start = Clock::now();
    takes.resize(1);
    takes[0].scene = scene.get();
    takes[0].label = to_string(scene->controller.type);
    takes[0].state = initial_state(*scene, std::move(owned));
    observers = {&*files, &signals};
    if (trajectories) observers.push_back((trajectory_file = trajectories->open(*scene, out, 0)).get());
  }

  void finish(double wall_seconds, const std::string& render = "") {
    State& state = takes[0].state;
    // Ctrl-C between steps, or while a Python controller ran (the run then stopped in that step's control stage).
    const bool interrupted = signals.raised.has_value() || (python && python->interrupted());
    files->publish(*scene, state, wall_seconds, takes[0].outcome == RunOutcome::Completed, interrupted ? "SIGINT" : "",
                   render);
    if (signals.raised) {
      py::error_already_set raised = std::move(*signals.raised);
      signals.raised.reset();
      throw raised;
    }
    if (takes[0].outcome == RunOutcome::Fault)  // KeyboardInterrupt too, when f was interrupted
      raise_fault(*scene, state, python, "; wrote " + out + "/metrics.csv and " + out + "/summary.json up to t = " +
                                             std::to_string(state.time) + " s, marked incomplete");
  }

  std::string out;
  std::shared_ptr<const Scene> scene;
  PythonController* python = nullptr;  // the take's controller, if it is Python's
  std::optional<OutputFolder> folder;
  std::optional<RunFiles> files;
  Clock::time_point start;
  std::vector<Take> takes;
  PythonSignals signals;
  std::unique_ptr<RunObserver> trajectory_file;
  std::vector<RunObserver*> observers;
};

// tubeswarm.run: what `tubeswarm run SCENE --out DIR` writes, from this process.
void run_into(const SceneHandle& handle, const std::string& out, py::object controller, py::object density) {
  FolderRun r(handle, out, controller, density);
  {
    py::gil_scoped_release release;
    r.takes[0].outcome = run(*r.scene, r.takes[0].state, r.observers);
  }
  r.finish(seconds_since(r.start));
}

// tubeswarm.render: what `tubeswarm render SCENE --out DIR` writes but the plots: video.mp4 (with ffmpeg on
// PATH), frames/ if asked, the run's files with the recording in summary.json, trajectories.h5 if asked.
void render_into(const SceneHandle& handle, const std::string& out, py::object controller, py::object density,
                 bool frames) {
  namespace fs = std::filesystem;
  RecordingOptions options;
  if (find_program("ffmpeg")) options.video_path = (fs::path(out) / "video.mp4").string();
  else if (!frames)
    throw py::value_error("ffmpeg is not on PATH, so no video can be written (apt-get install ffmpeg); PNG frames "
                          "need no ffmpeg: render(..., frames=True)");
  const RendererModule& renderer = load_renderer(core_folder());
  FolderRun r(handle, out, controller, density);
  if (frames) {
    options.frames_dir = (fs::path(out) / "frames").string();
    prepare_output_dir(options.frames_dir);
  }
  RecordingReport report;
  {
    py::gil_scoped_release release;
    report = renderer.record(r.takes, options, r.observers);
  }
  r.finish(report.wall_seconds, renderer.render_json(report));
}

}  // namespace

}  // namespace tubeswarm::python

PYBIND11_MODULE(_tubeswarm, m) {
  using namespace tubeswarm;
  using namespace tubeswarm::python;
  m.doc() = "tubeswarm's simulation (C++), wrapped by the tubeswarm package";
  m.attr("__version__") = TUBESWARM_VERSION;
  py::object value_error = py::module_::import("builtins").attr("ValueError");
  py::object runtime_error = py::module_::import("builtins").attr("RuntimeError");
  py::object types = py::module_::import("types");
  auto exception_type = [&](const char* name, py::object base, const char* doc) {
    py::dict body;
    body["__doc__"] = doc;
    body["__module__"] = "tubeswarm";
    py::object type = py::module_::import("builtins").attr("type")(name, py::make_tuple(base), body);
    m.attr(name) = type;
    return type;
  };
  exception_type("SceneError", value_error,
                 "A scene that cannot be loaded: file, line and column (1-based), field and message, as the "
                 "command line prints them (exit status 2 there).");
  py::object fault = exception_type("RunFault", runtime_error,
                                    "A run stopped by a runtime fault: step, time, robot and stage say where; the "
                                    "outputs written are marked incomplete.");
  exception_type("ControllerError", fault,
                 "A Python controller raised, or returned NaN or the wrong shape; __cause__ is what it raised.");

  py::class_<SceneHandle>(m, "Scene", "An immutable scene, as loaded from its YAML file")
      .def_property_readonly("name", [](const SceneHandle& h) { return h.scene->name; })
      .def_property_readonly("source", [](const SceneHandle& h) { return h.scene->source; })
      .def_property_readonly("robot_count", [](const SceneHandle& h) { return h.scene->robot_count(); })
      .def_property_readonly("dt", [](const SceneHandle& h) { return h.scene->simulation.dt; })
      .def_property_readonly("duration", [](const SceneHandle& h) { return h.scene->simulation.duration; })
      .def_property_readonly("total_steps", [](const SceneHandle& h) { return h.scene->total_steps(); })
      .def_property_readonly("controller", [](const SceneHandle& h) { return std::string(to_string(h.scene->controller.type)); })
      .def_property_readonly("tube_length", [](const SceneHandle& h) { return h.scene->tube.length(); })
      .def_property_readonly("tube_closed", [](const SceneHandle& h) { return h.scene->tube.closed(); })
      .def_property_readonly("safety_radius", [](const SceneHandle& h) { return h.scene->robots.safety_radius; })
      .def_property_readonly("body_radius", [](const SceneHandle& h) { return h.scene->robots.body_radius; })
      .def_property_readonly("v_max", [](const SceneHandle& h) { return h.scene->controller.v_max; })
      .def_property_readonly("text", [](const SceneHandle& h) { return h.scene->text; })
      .def_property_readonly("placement_blocks", [](const SceneHandle& h) { return h.scene->placement_follows_seed.size(); },
                             "how many entries robots.placement has (robots.placement.K.jitter for K below it)")
      .def_property_readonly("overrides", [](const SceneHandle& h) { return h.scene->overrides; },
                             "the overrides it was loaded with, as 'field=value' texts (load_scene takes them back)")
      .def("widths", [](const SceneHandle& h, py::array_t<double, py::array::c_style | py::array::forcecast> l) {
        py::array_t<double> upper(l.request().shape), lower(l.request().shape);
        const double* in = l.data();
        double *u = upper.mutable_data(), *d = lower.mutable_data();
        for (py::ssize_t k = 0; k < l.size(); ++k) {
          u[k] = h.scene->tube.r_u(in[k]).value;
          d[k] = h.scene->tube.r_d(in[k]).value;
        }
        return py::make_tuple(upper, lower);
      }, py::arg("l"), "(r_u(l), r_d(l)) [m]: the half-widths above and below C(l) at each l")
      .def("frames", [](const SceneHandle& h, py::array_t<double, py::array::c_style | py::array::forcecast> l) {
        const auto n = l.size();
        py::array_t<double> point({n, py::ssize_t{2}}), tangent({n, py::ssize_t{2}}), curvature(n);
        auto p = point.mutable_unchecked<2>(), t = tangent.mutable_unchecked<2>();
        for (py::ssize_t k = 0; k < n; ++k) {
          const Tube& tube = h.scene->tube;
          const double at = tube.closed() ? l.data()[k] - tube.length() * std::floor(l.data()[k] / tube.length())
                                          : std::clamp(l.data()[k], 0.0, tube.length());
          const CurveFrame f = tube.frame(at);
          p(k, 0) = f.point.x();
          p(k, 1) = f.point.y();
          t(k, 0) = f.tangent.x();
          t(k, 1) = f.tangent.y();
          curvature.mutable_data()[k] = f.curvature;
        }
        return py::make_tuple(point, tangent, curvature);
      }, py::arg("l"), "(C(l), t_c(l), kappa(l)) at each l: N x 2, N x 2, N")
      .def("walls", [](const SceneHandle& h) {
        auto polyline = [](const std::vector<Vec2>& points) {
          py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
          auto v = a.mutable_unchecked<2>();
          for (size_t k = 0; k < points.size(); ++k) {
            v(static_cast<py::ssize_t>(k), 0) = points[k].x();
            v(static_cast<py::ssize_t>(k), 1) = points[k].y();
          }
          return a;
        };
        return py::make_tuple(polyline(h.scene->walls.upper()), polyline(h.scene->walls.lower()));
      }, "(p_u, p_d): the walls as Box2D sees them, two polylines M x 2 [m]")
      .def_property_readonly("arena", [](const SceneHandle& h) -> py::object {
        if (!h.scene->arena.present) return py::none();
        const ArenaParams& a = h.scene->arena;
        return py::make_tuple(a.lo.x(), a.lo.y(), a.hi.x(), a.hi.y());
      }, "(x_lo, y_lo, x_hi, y_hi) of the arena, or None")
      .def("describe", [](const SceneHandle& h) { return describe_scene(*h.scene); },
           "What `tubeswarm validate` prints of it")
      .def("preflight", [](const SceneHandle& h) { return preflight_of(*h.scene); },
           "The safety preflight (docs/safety.md) as a dict; 'text' as `tubeswarm run` prints it")
      .def("__repr__", [](const SceneHandle& h) {
        return "<tubeswarm.Scene '" + h.scene->name + "' from " + h.scene->source + ": " +
               std::to_string(h.scene->robot_count()) + " robots, " + to_string(h.scene->controller.type) + ">";
      });

  m.def("_load_scene", &load, py::arg("path"), py::arg("assignments"));
  m.def("_run", &run_into, py::arg("scene"), py::arg("out"), py::arg("controller"), py::arg("density"));
  m.def("_render", &render_into, py::arg("scene"), py::arg("out"), py::arg("controller"), py::arg("density"),
        py::arg("frames"));
  m.def("_core_folder", &core_folder);
  m.def("_write_atomically", [](const std::string& path, const py::bytes& data) { write_atomically(path, data); },
        py::arg("path"), py::arg("data"), "base/file_system's writer: a new temporary renamed over the name, never "
        "through a link");

  bind_controller(m);
  bind_simulation(m);
}
