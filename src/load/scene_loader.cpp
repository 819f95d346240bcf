#include "load/scene_loader.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

#include "base/interrupt.hpp"
#include "engine/controllers/plugin.hpp"
#include "engine/density.hpp"
#include "engine/robot_model.hpp"
#include "load/inflow_reader.hpp"
#include "load/physics_limits.hpp"
#include "load/placement_reader.hpp"
#include "load/scene_values.hpp"
#include "load/tube_reader.hpp"
#include "load/work_budget.hpp"
#include "load/yaml_reader.hpp"

namespace tubeswarm {

namespace {

using namespace load;

constexpr int kRobotariumRobots = 50;  // the testbed's most (../shared/docs/robotarium.md)
constexpr long kMaxLatencySteps = 10000;
constexpr double kMaxLatencyBytes = 1e9;    // the positions kept for robots.latency_steps
constexpr double kMinBarrierRate = 0.1;      // [1/s] safety.barrier_rate
constexpr long kMaxSteps = 1'000'000'000;
constexpr double kMarginRoundoff = 1e-12;   // relative: a margin of r_a - r_s as computed is still r_a - r_s

// The scene's sections (docs/scene-format.md), read in the order their defaults depend on each other: the
// tube's language (tube_reader.hpp) and the placement (placement_reader.hpp) are readers of their own;
// the checks of the whole scene (physics_limits.hpp, work_budget.hpp) run once the robots are placed.
class SceneReader {
 public:
  SceneReader(YamlSource& source, const SceneLimits& limits)
      : source_(source), limits_(limits), placement_(limits, given_) {}
  Scene read(const YAML::Node& root);

 private:
  void read_controller(YamlMap& m, Scene& s);
  void read_simulation(YamlMap& m, Scene& s);
  void read_output(YamlMap& m, Scene& s);
  void read_render(YamlMap& m, Scene& s);
  void read_robot_params(YamlMap& robots, Scene& s);
  void read_safety(YamlMap& m, Scene& s);
  void read_arena(YamlMap& m, Scene& s);
  void load_plugin(Scene& s) const;

  YamlSource& source_;
  SceneLimits limits_;
  GivenFields given_;                    // where the whole-scene checks blame
  PlacementReader placement_;
  std::optional<YamlValue> latency_;     // robots.latency_steps, checked once the robots are placed
  std::optional<YamlValue> until_;       // simulation.until: all_exited, refused on a loop (no robot leaves one)
  std::optional<YamlValue> plugin_, params_;  // loaded and checked once everything else is valid
  // output.sections and section_length, read once the tube and the robots are known
  std::optional<YamlValue> sections_, section_length_;
  void check_sections(Scene& s) const;
};

Scene SceneReader::read(const YAML::Node& root) {
  const YamlValue top(root, "", &source_, YAML::Mark());
  if (!root.IsDefined() || root.IsNull())
    top.fail("the scene is empty: expected a mapping with the fields tube and robots");
  YamlMap m(top);
  m.reject_unknown({"name", "description", "tube", "robots", "controller", "simulation", "safety", "arena", "output",
                    "render"});
  Scene s;
  s.source = source_.file;
  s.name = std::filesystem::path(source_.file).stem().string();
  if (auto v = m.get("name")) s.name = v->text();
  if (auto v = m.get("description")) v->text();
  if (auto v = m.get("controller")) {
    YamlMap c(*v);
    read_controller(c, s);
  }
  if (auto v = m.get("simulation")) {
    YamlMap c(*v);
    read_simulation(c, s);
  }
  if (auto v = m.get("output")) {
    YamlMap c(*v);
    read_output(c, s);
  }
  std::optional<YamlValue> safety_v = m.get("safety");
  if (auto v = m.get("render")) {
    YamlMap c(*v);
    read_render(c, s);
  }
  const YamlValue tube_v = m.require("tube", "the virtual tube: its curve and widths");
  const YamlValue robots_v = m.require("robots", "the swarm: radii and placement");
  YamlMap robots(robots_v);
  read_robot_params(robots, s);
  // The safety block's defaults scale with the robots and their speed.
  s.safety.margin = 0.1 * s.robots.safety_radius;
  s.safety.stall_speed = 0.05 * s.controller.k1;
  if (safety_v) {
    YamlMap c(*safety_v);
    read_safety(c, s);
  }
  const std::optional<YamlValue> arena_v = m.get("arena");
  m.finish();
  s.tube = TubeReader(limits_).read_tube(tube_v, s.robots, s.walls);
  if (until_ && s.tube.closed())
    until_->fail("a closed tube has no exit, so all_exited would never end the run: expected duration here");
  if (arena_v) {
    YamlMap c(*arena_v);
    read_arena(c, s);
  }
  const std::optional<YamlValue> inflow_v = robots.get("inflow"), recycle_v = robots.get("recycle");
  // With arrivals the tube may start empty; otherwise the placement is the swarm.
  const std::optional<YamlValue> placement_v =
      inflow_v ? robots.get("placement")
               : std::optional<YamlValue>(robots.require("placement", "a list of grid, positions or random blocks"));
  if (placement_v) placement_.read(*placement_v, s);
  if (auto limit = robots.get("limit")) {
    const long n = limit->integer(1, kMaxRobots);
    if (n > s.robot_count())
      limit->fail("the placement has only " + std::to_string(s.robot_count()) + " robots, fewer than the limit " +
                  std::to_string(n));
    s.initial_positions.resize(static_cast<size_t>(n));
    s.placement_l.resize(static_cast<size_t>(n));
    s.initial_headings.resize(static_cast<size_t>(n), NAN);
    placement_.keep_first(n);
  }
  robots.finish();
  if (latency_) s.robots.latency_steps = static_cast<int>(latency_->integer(0, kMaxLatencySteps));
  check_physics(s, given_);
  placement_.check_initial_swarm(s);
  read_inflow(inflow_v, recycle_v, s, limits_);
  check_sections(s);
  // Every id counts from here on: those reserved for arrivals too.
  if (latency_) {
    const double bytes = 16.0 * s.robot_count() * (s.robots.latency_steps + 1);
    if (bytes > kMaxLatencyBytes)
      latency_->fail("keeping " + std::to_string(s.robots.latency_steps) + " steps of " + std::to_string(s.robot_count()) +
                     " positions takes " + fmt(bytes / 1e9) + " GB, more than the 1 GB allowed: expected fewer steps");
  }
  if (s.arena.robotarium_checks && s.robot_count() > kRobotariumRobots)
    arena_v->fail("the Robotarium holds at most " + std::to_string(kRobotariumRobots) + " robots; this scene places or reserves " +
                  std::to_string(s.robot_count()) + ": expected robotarium_checks: false or fewer robots");

  check_controller(s, given_);
  // The robots in the tube at once: no more than the tube's area packs, however many ids arrivals reserve.
  const double at_once =
      s.placed_count() + std::min<double>(s.inflow.capacity, kDiscPacking * s.tube.area() /
                                                                 (std::numbers::pi * s.robots.safety_radius * s.robots.safety_radius));
  check_work_per_step(s, at_once, placement_v ? *placement_v : *inflow_v, given_.bandwidth);
  load_plugin(s);
  return s;
}

// Longer than most: the controller block's fields one after another, each a few lines.
// A Python name: a letter or _, then letters, digits or _ (ASCII: what a scene names is kept plain).
bool is_python_identifier(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char ch) { return ch == '_' || std::isalnum(static_cast<unsigned char>(ch)); });
}

void SceneReader::read_controller(YamlMap& m, Scene& s) {
  ControllerParams& c = s.controller;
  if (auto v = m.get("type")) {
    c.type = *controller_type(v->choice(controller_names()));
    given_.controller_type = *v;
  }
  // Fields one controller reads are refused under another: set and silently unread, they would mislead.
  auto only_for = [&](const char* key, ControllerType type) -> std::optional<YamlValue> {
    std::optional<YamlValue> v = m.get(key);
    if (v && c.type != type)
      v->fail(std::string("is read only by controller.type: ") + to_string(type) + ", and this scene's controller is " +
              to_string(c.type) + ": expected type: " + to_string(type) + " or no " + key);
    return v;
  };
  if (auto v = only_for("sensing_radius", ControllerType::Decentralized)) c.sensing_radius = v->positive();
  if ((given_.comm_radius = only_for("comm_radius", ControllerType::Decentralized))) c.comm_radius = given_.comm_radius->positive();
  if (auto v = only_for("hop_steps", ControllerType::Decentralized)) c.hop_steps = static_cast<int>(v->integer(0, 1000));
  if (auto v = only_for("message_loss", ControllerType::Decentralized)) {
    c.message_loss = v->at_least(0.0);
    if (c.message_loss >= 1.0)
      v->fail("expected a probability below 1 (at 1 no message ever arrives), got " + v->shown());
  }
  if (auto v = only_for("known_n", ControllerType::Decentralized)) c.known_n = v->boolean();
  if ((given_.report_lifetime = only_for("report_lifetime", ControllerType::Decentralized)))
    c.report_lifetime = given_.report_lifetime->positive();
  if ((plugin_ = only_for("plugin", ControllerType::Plugin))) {
    std::filesystem::path path = plugin_->text();
    if (path.is_relative() && !source_.file.empty()) path = std::filesystem::path(source_.file).parent_path() / path;
    c.plugin_path = path.lexically_normal().string();  // loaded once the rest of the scene is valid (load_plugin)
    std::error_code ec;
    if (!std::filesystem::is_regular_file(c.plugin_path, ec))
      plugin_->fail((std::filesystem::exists(c.plugin_path, ec) ? c.plugin_path + " is not a file"
                                                                 : "no such file: " + c.plugin_path) +
                    " (expected a shared library built against src/engine/controller_api.hpp)");
  } else if (c.type == ControllerType::Plugin) {
    (given_.controller_type ? *given_.controller_type : m.value())
        .fail("plugin needs controller.plugin: the path of a shared library built against "
              "src/engine/controller_api.hpp (docs/controllers.md)");
  }
  if (auto v = only_for("module", ControllerType::Python)) {
    std::filesystem::path path = v->text();
    if (path.is_relative() && !source_.file.empty()) path = std::filesystem::path(source_.file).parent_path() / path;
    c.python_module = path.lexically_normal().string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(c.python_module, ec))
      v->fail((std::filesystem::exists(c.python_module, ec) ? c.python_module + " is not a file"
                                                             : "no such file: " + c.python_module) +
              " (expected a Python file defining the controller's function)");
  }
  if (auto v = only_for("function", ControllerType::Python)) {
    c.python_function = v->text();
    if (!is_python_identifier(c.python_function))
      v->fail("expected the name of a function in controller.module (letters, digits and _), got " + v->shown());
  }
  if (c.type == ControllerType::Python && !limits_.python_controllers)
    (given_.controller_type ? *given_.controller_type : m.value())
        .fail("a python controller runs from Python, not from the command line: "
              "tubeswarm.run(tubeswarm.load_scene(\"" + source_.file + "\"), out=DIR) (docs/python.md)");
  if (c.type == ControllerType::Python && c.python_module.empty() && m.get("function"))
    m.get("function")->fail("controller.function needs controller.module: the Python file that defines it");
  if (auto v = (params_ = c.type == ControllerType::Python ? only_for("params", ControllerType::Python)
                                                            : only_for("params", ControllerType::Plugin))) {
    if (!v->is_map()) v->fail("expected a mapping of names to numbers, such as {v_limit: 2.5}, got " + v->shown());
    YamlMap params(*v);
    for (const std::string& key : params.keys()) c.plugin_params.emplace_back(key, params.get(key)->number());
    params.finish();
  }
  c.k1 = m.positive("k1", c.k1);
  c.k2 = m.positive("k2", c.k2);
  c.k3 = m.positive("k3", c.k3);
  if (auto v = m.get("k4")) c.k4 = v->at_least(0.0);
  if (auto v = m.get("h")) {
    c.h = v->positive();
    given_.bandwidth = given_.h = *v;
  }
  for (auto [key, field] : {std::pair{"eps_m", &c.eps_m}, {"eps_s", &c.eps_s}, {"eps_t", &c.eps_t}}) {
    if (auto v = m.get(key)) {
      *field = v->positive();
      if (*field >= 0.5) v->fail("expected a small positive number (below 0.5), got " + v->shown());
    }
  }
  c.v_max = m.positive("v_max", c.v_max);
  given_.v_max = m.get("v_max");
  if (auto v = m.get("kde_cutoff")) {
    if (!given_.bandwidth) given_.bandwidth = *v;
    if (v->is_scalar() && v->node().Scalar() == "exact") c.kde_cutoff = 0.0;
    else if ((c.kde_cutoff = v->at_least(0.0)) > 0.0 && c.kde_cutoff < 2.0)
      v->fail("expected exact, or a cutoff of at least 2 bandwidths (what is left out then weighs at most "
              "exp(-c^2/2) of the kernel mass), got " + v->shown());
  }
  if (auto v = m.get("kde_method")) {
    const std::string method = v->choice({"exact", "cutoff", "fast"});
    const bool exact_cutoff = c.kde_cutoff == 0.0;
    if (method == "exact") {  // every pair: a cutoff is not read, so a sweep can switch methods on one scene
      c.kde_method = KdeMethod::Exact;
      c.kde_cutoff = 0.0;
    } else if (exact_cutoff) {
      v->fail(method + " sums the pairs within kde_cutoff bandwidths, but kde_cutoff is exact; give kde_cutoff a "
              "number (8 by default) or kde_method: exact");
    } else {
      c.kde_method = method == "fast" ? KdeMethod::Fast : KdeMethod::Cutoff;
    }
  } else if (c.kde_cutoff == 0.0) {
    c.kde_method = KdeMethod::Exact;
  } else if (c.kde_cutoff > kFastCutoffLimit) {
    c.kde_method = KdeMethod::Cutoff;  // the default, fast, keeps its bound only up to this cutoff (below)
  }
  // fast's exponentials are clamped at -700 (exp_lanes): its kernels keep their bound up to 37 bandwidths.
  if (c.kde_method == KdeMethod::Fast && c.kde_cutoff > kFastCutoffLimit)
    m.get("kde_cutoff")->fail("kde_method: fast keeps its kernels within 4e-13 of exp's up to a cutoff of 37 "
                              "bandwidths; expected at most 37 (exp(-37^2/2) = 1e-297 is left out), or kde_method: "
                              "cutoff or exact, got " + m.get("kde_cutoff")->shown());
  // u4_scaling and u4_cap are read by the flow-adaptive law only (controller.cpp), not by the baseline or a
  // plugin. They are not refused there, since compare and sweeps switch controller.type on one scene;
  // summary.json and validate leave them out or say so.
  if (auto v = m.get("u4_scaling")) {
    const std::string scaling = v->choice({"capped", "exact", "steps"});
    c.u4_scaling = scaling == "capped" ? U4Scaling::Capped : scaling == "exact" ? U4Scaling::Exact : U4Scaling::Steps;
  }
  if (auto v = m.get("u4_cap")) {
    c.u4_cap = v->positive();
    if (c.u4_cap >= 1.0)
      v->fail("expected c_max in (0, 1): at 1, u4 can cancel u123 and the barriers with it (docs/safety.md); "
              "got " + v->shown());
  }
  if (auto v = m.get("tube_keeping"))
    c.tube_keeping = v->choice({"section", "euclidean"}) == "section" ? TubeKeeping::Section : TubeKeeping::Euclidean;
  if (c.type == ControllerType::Decentralized) {  // unless given: four bandwidths, the middle of 2 h .. 8 h
    if (c.sensing_radius == 0.0) c.sensing_radius = 4.0 * c.h;
    if (c.comm_radius == 0.0) c.comm_radius = 4.0 * c.h;
  }
  m.finish();
}

void SceneReader::read_safety(YamlMap& m, Scene& s) {
  SafetyParams& p = s.safety;
  if (auto v = m.get("margin")) {
    p.margin = v->at_least(0.0);
    // r_a - r_s itself is allowed: 0.7 - 0.5 is 0.19999999999999996 in doubles, and 0.2 must pass.
    if (p.margin > (s.robots.avoidance_radius - s.robots.safety_radius) * (1.0 + kMarginRoundoff))
      v->fail("expected a margin of at most r_a - r_s = " + fmt(s.robots.avoidance_radius - s.robots.safety_radius) +
              " m (where the barriers begin), got " + v->shown());
  }
  p.stall_speed = m.positive("stall_speed", p.stall_speed);
  p.stall_seconds = m.positive("stall_seconds", p.stall_seconds);
  if (auto v = m.get("filter"))
    p.filter = v->choice({"barrier_certificate", "none"}) == "none" ? SafetyFilter::None : SafetyFilter::BarrierCertificate;
  if (auto v = m.get("barrier_rate")) {
    p.barrier_rate = v->positive();
    if (p.barrier_rate < kMinBarrierRate)
      v->fail("expected a barrier rate of at least " + fmt(kMinBarrierRate) + " /s (slower, the conditions reach every robot "
              "and hold robots that near each other almost still), got " + v->shown());
    if (p.filter == SafetyFilter::None)
      v->fail("barrier_rate is read only by the safety filter, and safety.filter is none: remove it, or set the filter");
  }
  m.finish();
}

void SceneReader::read_arena(YamlMap& m, Scene& s) {
  ArenaParams& a = s.arena;
  a.present = true;
  const YamlValue from = m.require("from", "a corner [x, y]"), to = m.require("to", "the opposite corner [x, y]");
  a.lo = bounded_point(from).cwiseMin(bounded_point(to));
  a.hi = bounded_point(from).cwiseMax(bounded_point(to));
  if ((a.hi - a.lo).minCoeff() <= 0.0) to.fail("expected a corner that differs from 'from' in x and in y, got " + to.shown());
  Vec2 lo = s.walls.lower().front(), hi = lo;
  for (const auto* wall : {&s.walls.upper(), &s.walls.lower()})
    for (const Vec2& p : *wall) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  if ((lo.array() < a.lo.array()).any() || (hi.array() > a.hi.array()).any())
    m.value().fail("the tube's walls reach from " + fmt(lo) + " to " + fmt(hi) + ", outside the arena from " + fmt(a.lo) +
                   " to " + fmt(a.hi) + ": expected an arena around the tube");
  if (auto v = m.get("robotarium_checks")) a.robotarium_checks = v->boolean();
  m.finish();
}

void SceneReader::read_simulation(YamlMap& m, Scene& s) {
  SimulationParams& p = s.simulation;
  if (auto v = m.get("dt")) {
    given_.dt = *v;
    p.dt = v->positive();
    if (p.dt > 1.0) v->fail("expected a time step of at most 1 s, got " + v->shown());
  }
  p.duration = m.positive("duration", p.duration);
  if (auto v = m.get("seed")) p.seed = static_cast<std::uint64_t>(v->integer(0, 1L << 53));
  if (auto v = m.get("velocity_iterations")) p.velocity_iterations = static_cast<int>(v->integer(1, 1000));
  if (auto v = m.get("position_iterations")) p.position_iterations = static_cast<int>(v->integer(1, 1000));
  if (auto v = m.get("threads")) p.threads = static_cast<int>(v->integer(0, 256));
  if (auto v = m.get("until")) {
    p.until_all_exited = v->choice({"duration", "all_exited"}) == "all_exited";
    if (p.until_all_exited) until_ = *v;
  }
  if (p.duration / p.dt > static_cast<double>(kMaxSteps))
    m.value().fail("duration / dt = " + fmt(p.duration / p.dt) + " steps, more than " +
                   std::to_string(kMaxSteps));
  m.finish();
}

void SceneReader::read_output(YamlMap& m, Scene& s) {
  if (auto v = m.get("every")) s.output.every = static_cast<int>(v->integer(1, 1'000'000'000));
  if (auto v = m.get("amd_window_start")) s.output.amd_window_start = v->at_least(0.0);
  if (auto v = m.get("trajectories")) s.output.trajectories = v->boolean();
  if (auto v = m.get("exit_rate_window")) s.output.exit_rate_window = v->positive();
  // At or past the duration (a short --duration of a traffic scene) the window is empty: summary.json's flow
  // figures are null then, never made of the warm-up.
  if (auto v = m.get("measure_from")) s.output.measure_from = v->at_least(0.0);
  sections_ = m.get("sections");  // positions on the curve: read once the tube is (check_sections)
  if ((section_length_ = m.get("section_length"))) s.output.section_length = section_length_->positive();
  m.finish();
}

void SceneReader::check_sections(Scene& s) const {
  if (!section_length_) s.output.section_length = 4.0 * s.robots.safety_radius;  // two robots' diameters
  if (!sections_) return;
  const std::vector<YamlValue> items = sections_->items(1);
  if (items.size() > kMaxSections) sections_->fail("expected at most " + std::to_string(kMaxSections) + " sections");
  std::vector<double>& l = s.output.sections;
  for (const YamlValue& item : items) {
    l.push_back(read_position(item, s.tube.curve()));  // l in metres, or {x: ...} / {y: ...}
    if (s.tube.closed() && l.back() >= s.tube.length())
      item.fail("on a closed tube C(L) is C(0): expected l below " + fmt(s.tube.length()) + " m (0 for that section)");
    if (l.size() > 1 && !(l.back() > l[l.size() - 2]))
      item.fail("expected sections in increasing l, each after the one before (l = " + fmt(l[l.size() - 2]) +
                " m), got l = " + fmt(l.back()) + " m");
  }
}

void SceneReader::read_render(YamlMap& m, Scene& s) {
  RenderParams& r = s.render;
  auto even = [](const YamlValue& v, long lo, long hi) {
    const long n = v.integer(lo, hi);
    if (n % 2 != 0) v.fail("expected an even number of pixels (H.264 in yuv420p halves it), got " + v.shown());
    return static_cast<int>(n);
  };
  if (auto v = m.get("width")) r.width = even(*v, kMinFrameSize, kMaxFrameWidth);
  if (auto v = m.get("height")) r.height = even(*v, kMinFrameSize, kMaxFrameHeight);
  if (auto v = m.get("fps")) r.fps = static_cast<int>(v->integer(1, kMaxFps));
  if (auto v = m.get("samples")) {
    r.samples = static_cast<int>(v->integer(1, 8));
    if (r.samples != 1 && r.samples != 2 && r.samples != 4 && r.samples != 8)
      v->fail("expected 1, 2, 4 or 8 samples per pixel, got " + v->shown());
  }
  if (auto v = m.get("layer")) {
    const std::string layer = v->choice({"density", "error", "none"});
    r.layer = layer == "density" ? DensityLayer::Density : layer == "error" ? DensityLayer::Error : DensityLayer::None;
  }
  if (auto v = m.get("camera")) r.camera = v->choice({"fit", "follow"}) == "fit" ? CameraMode::Fit : CameraMode::Follow;
  if (auto v = m.get("velocity_arrows")) r.velocity_arrows = v->boolean();
  if (auto v = m.get("hud")) r.hud = v->boolean();
  if (auto v = m.get("labels")) r.labels = v->choice({"none", "ids"}) == "ids" ? RobotLabels::Ids : RobotLabels::None;
  if (auto v = m.get("density_scale")) r.density_scale = v->positive();
  if (auto v = m.get("error_scale")) r.error_scale = v->positive();
  if (auto v = m.get("graph")) r.graph = v->boolean();
  if (auto v = m.get("estimates")) r.estimates = v->boolean();
  m.finish();
}

void SceneReader::read_robot_params(YamlMap& m, Scene& s) {
  RobotParams& r = s.robots;
  r.safety_radius = m.positive("safety_radius", r.safety_radius);
  const auto ra = m.get("avoidance_radius");
  if (ra) r.avoidance_radius = ra->positive();
  if (r.avoidance_radius <= r.safety_radius) {
    const YamlValue& at = ra ? *ra : m.value();
    at.fail("avoidance_radius r_a = " + fmt(r.avoidance_radius) +
            " m must be larger than safety_radius r_s = " + fmt(r.safety_radius) + " m");
  }
  r.body_radius = m.positive("body_radius", r.safety_radius);
  given_.body_radius = m.get("body_radius");
  if (auto v = m.get("model")) {
    std::vector<std::string> names;
    for (const RobotModelSpec& spec : kRobotModels) names.emplace_back(spec.name);
    const std::string model = v->choice(names);
    for (const RobotModelSpec& spec : kRobotModels)
      if (model == spec.name) r.model = spec.model;
  }
  // Each model's own fields, refused under another model rather than silently unused (a field two models
  // share is each one's).
  const RobotModelSpec& own = model_spec(r.model);
  auto owns = [&](const char* key) {
    return std::any_of(own.fields.begin(), own.fields.end(), [&](const char* f) { return f && std::strcmp(f, key) == 0; });
  };
  for (const RobotModelSpec& spec : kRobotModels)
    for (const char* key : spec.fields)
      if (key != nullptr && !owns(key) && m.has(key))
        m.get(key)->fail(std::string("'") + key + "' is a field of model: " + spec.name + "; this scene's model is " +
                         to_string(r.model));
  if (r.model == RobotModel::Unicycle) {
    for (auto [key, field] : {std::pair{"lookahead", &r.lookahead}, {"wheel_radius", &r.wheel_radius},
                              {"axle_length", &r.axle_length}, {"max_wheel_speed", &r.max_wheel_speed},
                              {"max_speed", &r.max_speed}, {"max_turn_rate", &r.max_turn_rate}})
      *field = m.positive(key, *field);
    given_.max_turn_rate = m.get("max_turn_rate");
    if (auto v = m.get("wheel_saturation"))
      r.wheel_saturation = v->choice({"scale", "clip"}) == "clip" ? WheelSaturation::Clip : WheelSaturation::Scale;
    if (auto v = m.get("lookahead"); v && r.lookahead >= r.safety_radius + r.body_radius)
      v->fail("expected a lookahead below r_s + body_radius = " + fmt(r.safety_radius + r.body_radius) +
              " m: the controlled point would lie outside the robot's footprint and its safety disc");
  }
  if (r.model == RobotModel::DoubleIntegrator) r.max_acceleration = m.positive("max_acceleration", r.max_acceleration);
  if (auto v = m.get("noise")) {
    YamlMap noise(*v);
    if ((given_.velocity_noise = noise.get("velocity"))) r.velocity_noise = given_.velocity_noise->at_least(0.0);
    if ((given_.position_noise = noise.get("position"))) r.position_noise = given_.position_noise->at_least(0.0);
    noise.finish();
  }
  if (auto v = m.get("latency_steps")) latency_ = *v;
  if (auto v = m.get("dropout")) {
    r.dropout = v->at_least(0.0);
    if (r.dropout >= 1.0) v->fail("expected a probability below 1 (1 would never let a command through), got " + v->shown());
  }
}

// A plugin is code: it is loaded (its constructors run) only once everything else in the scene is valid,
// and not at all when the caller says so (validate --no-plugins, sweep --dry-run). Then its own checks.
void SceneReader::load_plugin(Scene& s) const {
  ControllerParams& c = s.controller;
  if (c.type != ControllerType::Plugin || !limits_.load_plugins) return;
  try {
    c.plugin = PluginLibrary::load(c.plugin_path);
  } catch (const PluginError& e) {
    plugin_->fail(e.what());
  }
  try {  // the plugin's own checks of the scene, and its needs(), before any output exists
    make_plugin_controller(s)->needs();
  } catch (const PluginError& e) {
    (params_ ? *params_ : *plugin_).fail(e.what());
  }
}

}  // namespace

Scene load_scene_text(const std::string& text, const std::string& file, const std::vector<Override>& overrides,
                      const SceneLimits& limits) {
  if (const size_t nul = text.find('\0'); nul != std::string::npos)
    throw SceneError(file + ":1:1", "", "not a text file (a NUL byte at offset " + std::to_string(nul) +
                                            "): expected a YAML scene");
  if (!is_utf8(file))
    throw SceneError("command line (scene file " + printable(file) + ")", "",
                     "the file name is not valid UTF-8 text; outputs name their scene file, so rename it");
  check_yaml_text(text, file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1),
                     "", "YAML syntax error: " + e.msg);
  }
  YamlSource source{file, {}};
  if (!overrides.empty() && (!root.IsDefined() || root.IsNull())) root = YAML::Node(YAML::NodeType::Map);
  for (const Override& o : overrides) apply_override(root, o, source);
  Scene scene = SceneReader(source, limits).read(root);
  scene.text = text;
  for (const Override& o : overrides) scene.overrides.push_back(o.assignment);
  return scene;
}

// Reads at most kMaxSceneBytes + 1 bytes from any kind of file (a device, a FIFO or standard input grow
// without end), so the cap holds whatever the file is; a stop signal ends a read that waits.
std::string read_yaml_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw SceneError(path, "", "is a folder, not a " + what);
  const std::string cap = std::to_string(kMaxSceneBytes >> 20) + " MB a " + what + " may be";
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > static_cast<std::uintmax_t>(kMaxSceneBytes))
    throw SceneError(path, "", "the " + what + " is " + std::to_string(size >> 20) + " MB, more than the " + cap);
  struct File {
    int fd = -1;
    ~File() {
      if (fd >= 0) ::close(fd);
    }
  } file;
  while ((file.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC)) < 0 && errno == EINTR)
    throw_if_interrupted(("opening the " + what).c_str());
  if (file.fd < 0) throw SceneError(path, "", std::string("cannot read the " + what + ": ") + std::strerror(errno));
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(file.fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) {
      throw_if_interrupted(("reading the " + what).c_str());
      continue;
    }
    if (n < 0) throw SceneError(path, "", std::string("cannot read the " + what + ": ") + std::strerror(errno));
    if (n == 0) return text;
    text.append(buffer, static_cast<size_t>(n));
    if (text.size() > static_cast<size_t>(kMaxSceneBytes))
      throw SceneError(path, "", "the " + what + " holds more than the " + cap + " (reading stopped there)");
  }
}

Scene load_scene(const std::string& path, const std::vector<Override>& overrides, const SceneLimits& limits) {
  return load_scene_text(read_yaml_file(path, "scene file"), path, overrides, limits);
}

std::vector<Override> set_overrides(const std::vector<std::string>& assignments) {
  return {assignments.begin(), assignments.end()};
}

}  // namespace tubeswarm

