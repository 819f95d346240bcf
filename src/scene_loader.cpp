#include "scene_loader.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

#include "consensus.hpp"
#include "controllers/plugin.hpp"
#include "density.hpp"
#include "expression.hpp"
#include "interrupt.hpp"
#include "physics.hpp"
#include "regularity.hpp"
#include "swarm.hpp"
#include "yaml_reader.hpp"

namespace tubeswarm {

namespace {

constexpr int kRobotariumRobots = 50;  // the testbed's most (../shared/docs/robotarium.md)
constexpr long kMaxLatencySteps = 10000;
constexpr double kMaxLatencyBytes = 1e9;    // the positions kept for robots.latency_steps
constexpr double kMaxConsensusBytes = 2e9;  // the decentralized controller's report tables
constexpr double kMinBarrierRate = 0.1;      // [1/s] safety.barrier_rate

constexpr double kJoinTolerance = 1e-6;        // [m] gap allowed where two pieces meet
constexpr double kEndsMeetTolerance = 1e-3;    // [m] an open curve ending this near its start was meant closed
constexpr double kJoinAngleTolerance = 1e-4;   // [rad] tangent jump allowed where two pieces meet
constexpr double kExpressionStep = 0.01;       // [m] sampling step of width expressions
constexpr long kMaxExpressionSamples = 1'000'000;
constexpr long kDefaultParametricSegments = 256;
constexpr double kDerivativeStep = 1e-6;       // central differences, relative to the parameter range
constexpr double kBytesPerRobot = 1024.0;      // rough memory per robot, for refusing huge swarms
constexpr long kMaxSteps = 1'000'000'000;
constexpr double kRandomCoverage = 0.5;        // share of a stretch's area random placement may cover

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
std::string fmt(const Vec2& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")"; }
double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }
double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// A point [x, y] with both coordinates within kMaxCoordinate.
Vec2 bounded_point(const YamlValue& v) {
  const Vec2 p = v.vec2();
  if (p.cwiseAbs().maxCoeff() > kMaxCoordinate)
    v.fail("coordinates must be within " + fmt(kMaxCoordinate) + " m of the origin, got " + fmt(p));
  return p;
}

// A direction given in degrees from +x, within one turn either way (cos and sin of 1e100 degrees are noise).
Vec2 heading(const YamlValue& v) {
  const double deg = v.number();
  if (std::abs(deg) > 360.0) v.fail("expected a heading in degrees from +x, from -360 to 360, got " + v.shown());
  return Vec2(std::cos(radians(deg)), std::sin(radians(deg)));
}

// A positive length within kMaxCoordinate.
double bounded_length(const YamlValue& v) {
  const double x = v.positive();
  if (x > kMaxCoordinate) v.fail("expected at most " + fmt(kMaxCoordinate) + " m, got " + v.shown());
  return x;
}

// The entries of a list with at most kMaxListEntries of them.
std::vector<YamlValue> bounded_items(const YamlValue& v, size_t min_count) {
  if (v.is_sequence() && v.node().size() > static_cast<size_t>(kMaxListEntries))
    v.fail("has " + std::to_string(v.node().size()) + " entries, more than the " + std::to_string(kMaxListEntries) + " allowed");
  return v.items(min_count);
}

// Refuses a placement that would bring the swarm to more than max_robots, before allocating it.
void check_robot_budget(const YamlValue& at, double total, long max_robots) {
  if (total > static_cast<double>(max_robots))
    at.fail("asks for " + fmt(total) + " robots in all, more than the " + std::to_string(max_robots) +
            " a scene may have (they would need about " + fmt(total * kBytesPerRobot / 1e9) + " GB)");
}

// Column offset of an expression error inside its YAML scalar (past an opening quote, at most its end).
int expression_column(const YamlValue& v, const ExpressionError& e) {
  const int length = static_cast<int>(v.node().Scalar().size());
  return std::clamp(e.position, 0, length) + (v.node().Tag() == "!" ? 1 : 0);
}

// Where the curve built so far ends: the next piece starts here unless it says otherwise.
struct CurveEnd {
  bool defined = false;
  Vec2 point = Vec2::Zero();
  Vec2 tangent = Vec2(1.0, 0.0);
};

class SceneReader {
 public:
  SceneReader(YamlSource& source, const SceneLimits& limits) : source_(source), limits_(limits) {}
  Scene read(const YAML::Node& root);

 private:
  void read_controller(YamlMap& m, Scene& s);
  void read_simulation(YamlMap& m, Scene& s);
  void read_output(YamlMap& m, Scene& s);
  void read_render(YamlMap& m, Scene& s);
  void read_robot_params(YamlMap& robots, Scene& s);
  Tube read_tube(const YamlValue& v, const RobotParams& robots, Walls& walls);  // walls: the tube's, checked
  Curve read_curve(const YamlValue& v, bool closed);
  std::vector<CurvePiece> read_piece(const YamlValue& v, CurveEnd& end);
  std::vector<CurvePiece> read_line(YamlMap& m, CurveEnd& end);
  std::vector<CurvePiece> read_arc(YamlMap& m, CurveEnd& end);
  std::vector<CurvePiece> read_polyline(YamlMap& m);
  std::vector<CurvePiece> read_spline(YamlMap& m);
  std::vector<CurvePiece> read_parametric(YamlMap& m);
  Vec2 start_point(YamlMap& m, const CurveEnd& end, const std::string& piece);
  WidthProfile read_width(const YamlValue& v, const Curve& curve);
  WidthProfile read_width_pieces(const YamlValue& v, const Curve& curve);
  double read_position(const YamlValue& v, const Curve& curve);
  Vec2 read_point(const YamlValue& v, const Curve& curve);
  void read_placement(const YamlValue& v, Scene& s);
  void read_safety(YamlMap& m, Scene& s);
  void read_arena(YamlMap& m, Scene& s);
  void check_initial_swarm(const Scene& s) const;
  void check_work_per_step(const Scene& s, double robots, const YamlValue& at) const;

  YamlSource& source_;
  SceneLimits limits_;
  std::vector<YamlValue> robot_origin_;  // the placement entry each robot came from
  std::vector<double> robot_jitter_;     // [m] the jitter of that entry
  std::optional<YamlValue> latency_;     // robots.latency_steps, checked once the robots are placed
  std::optional<YamlValue> bandwidth_;   // controller.h or kde_cutoff as given, where the work is blamed
  std::optional<YamlValue> until_;       // simulation.until: all_exited, refused on a loop (no robot leaves one)
  std::optional<YamlValue> controller_type_;  // controller.type as given
  std::optional<YamlValue> comm_radius_, report_lifetime_, plugin_, params_;  // checked once the robots are placed
  std::optional<YamlValue> v_max_, dt_, velocity_noise_, position_noise_, body_radius_, h_, max_turn_rate_;  // vs the physics
  void check_controller(const Scene& s) const;
  void check_physics(const Scene& s) const;
  void load_plugin(Scene& s) const;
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
  s.tube = read_tube(tube_v, s.robots, s.walls);
  if (until_ && s.tube.closed())
    until_->fail("a closed tube has no exit, so all_exited would never end the run: expected duration here");
  if (arena_v) {
    YamlMap c(*arena_v);
    read_arena(c, s);
  }
  read_placement(robots.require("placement", "a list of grid, positions or random blocks"), s);
  if (auto limit = robots.get("limit")) {
    const long n = limit->integer(1, kMaxRobots);
    if (n > s.robot_count())
      limit->fail("the placement has only " + std::to_string(s.robot_count()) + " robots, fewer than the limit " +
                  std::to_string(n));
    s.initial_positions.resize(static_cast<size_t>(n));
    s.placement_l.resize(static_cast<size_t>(n));
    robot_origin_.erase(robot_origin_.begin() + n, robot_origin_.end());
    robot_jitter_.resize(static_cast<size_t>(n));
  }
  robots.finish();
  if (latency_) {
    s.robots.latency_steps = static_cast<int>(latency_->integer(0, kMaxLatencySteps));
    const double bytes = 16.0 * s.robot_count() * (s.robots.latency_steps + 1);
    if (bytes > kMaxLatencyBytes)
      latency_->fail("keeping " + std::to_string(s.robots.latency_steps) + " steps of " + std::to_string(s.robot_count()) +
                     " positions takes " + fmt(bytes / 1e9) + " GB, more than the 1 GB allowed: expected fewer steps");
  }
  if (s.arena.robotarium_checks && s.robot_count() > kRobotariumRobots)
    arena_v->fail("the Robotarium holds at most " + std::to_string(kRobotariumRobots) + " robots; this scene places " +
                  std::to_string(s.robot_count()) + ": expected robotarium_checks: false or fewer robots");
  check_physics(s);
  check_initial_swarm(s);
  check_controller(s);
  check_work_per_step(s, s.robot_count(), robots.require("placement", ""));
  load_plugin(s);
  return s;
}

void SceneReader::read_controller(YamlMap& m, Scene& s) {
  ControllerParams& c = s.controller;
  if (auto v = m.get("type")) {
    const std::string type = v->choice({"flow_adaptive", "baseline", "decentralized", "plugin"});
    c.type = type == "baseline"        ? ControllerType::Baseline
             : type == "decentralized" ? ControllerType::Decentralized
             : type == "plugin"        ? ControllerType::Plugin
                                       : ControllerType::FlowAdaptive;
    controller_type_ = *v;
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
  if ((comm_radius_ = only_for("comm_radius", ControllerType::Decentralized))) c.comm_radius = comm_radius_->positive();
  if (auto v = only_for("hop_steps", ControllerType::Decentralized)) c.hop_steps = static_cast<int>(v->integer(0, 1000));
  if (auto v = only_for("message_loss", ControllerType::Decentralized)) {
    c.message_loss = v->at_least(0.0);
    if (c.message_loss >= 1.0)
      v->fail("expected a probability below 1 (at 1 no message ever arrives), got " + v->shown());
  }
  if (auto v = only_for("known_n", ControllerType::Decentralized)) c.known_n = v->boolean();
  if ((report_lifetime_ = only_for("report_lifetime", ControllerType::Decentralized)))
    c.report_lifetime = report_lifetime_->positive();
  if ((plugin_ = only_for("plugin", ControllerType::Plugin))) {
    std::filesystem::path path = plugin_->text();
    if (path.is_relative() && !source_.file.empty()) path = std::filesystem::path(source_.file).parent_path() / path;
    c.plugin_path = path.lexically_normal().string();  // loaded once the rest of the scene is valid (load_plugin)
    std::error_code ec;
    if (!std::filesystem::is_regular_file(c.plugin_path, ec))
      plugin_->fail((std::filesystem::exists(c.plugin_path, ec) ? c.plugin_path + " is not a file"
                                                                 : "no such file: " + c.plugin_path) +
                    " (expected a shared library built against src/controller_api.hpp)");
  } else if (c.type == ControllerType::Plugin) {
    (controller_type_ ? *controller_type_ : m.value())
        .fail("plugin needs controller.plugin: the path of a shared library built against "
              "src/controller_api.hpp (docs/controllers.md)");
  }
  if (auto v = (params_ = only_for("params", ControllerType::Plugin))) {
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
    bandwidth_ = h_ = *v;
  }
  for (auto [key, field] : {std::pair{"eps_m", &c.eps_m}, {"eps_s", &c.eps_s}, {"eps_t", &c.eps_t}}) {
    if (auto v = m.get(key)) {
      *field = v->positive();
      if (*field >= 0.5) v->fail("expected a small positive number (below 0.5), got " + v->shown());
    }
  }
  c.v_max = m.positive("v_max", c.v_max);
  v_max_ = m.get("v_max");
  if (auto v = m.get("kde_cutoff")) {
    if (!bandwidth_) bandwidth_ = *v;
    if (v->is_scalar() && v->node().Scalar() == "exact") c.kde_cutoff = 0.0;
    else if ((c.kde_cutoff = v->at_least(0.0)) > 0.0 && c.kde_cutoff < 2.0)
      v->fail("expected exact, or a cutoff of at least 2 bandwidths (what is left out then weighs at most "
              "exp(-c^2/2) of the kernel mass), got " + v->shown());
  }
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
    if (p.margin > (s.robots.avoidance_radius - s.robots.safety_radius) * (1.0 + 1e-12))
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
    dt_ = *v;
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
  m.finish();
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
  body_radius_ = m.get("body_radius");
  if (auto v = m.get("model")) {
    const std::string model = v->choice({"single_integrator", "unicycle", "double_integrator"});
    r.model = model == "unicycle" ? RobotModel::Unicycle
              : model == "double_integrator" ? RobotModel::DoubleIntegrator : RobotModel::SingleIntegrator;
  }
  // Each model's own fields, refused under another model rather than silently unused.
  const char* const unicycle_fields[] = {"lookahead", "wheel_radius", "axle_length", "max_wheel_speed", "max_speed",
                                         "max_turn_rate", "wheel_saturation"};
  for (const char* key : unicycle_fields)
    if (r.model != RobotModel::Unicycle && m.has(key))
      m.get(key)->fail(std::string("'") + key + "' is a field of model: unicycle; this scene's model is " + to_string(r.model));
  if (r.model != RobotModel::DoubleIntegrator && m.has("max_acceleration"))
    m.get("max_acceleration")->fail(std::string("'max_acceleration' is a field of model: double_integrator; this scene's model is ") +
                                    to_string(r.model));
  if (r.model == RobotModel::Unicycle) {
    for (auto [key, field] : {std::pair{"lookahead", &r.lookahead}, {"wheel_radius", &r.wheel_radius},
                              {"axle_length", &r.axle_length}, {"max_wheel_speed", &r.max_wheel_speed},
                              {"max_speed", &r.max_speed}, {"max_turn_rate", &r.max_turn_rate}})
      *field = m.positive(key, *field);
    max_turn_rate_ = m.get("max_turn_rate");
    if (auto v = m.get("wheel_saturation"))
      r.wheel_saturation = v->choice({"scale", "clip"}) == "clip" ? WheelSaturation::Clip : WheelSaturation::Scale;
    if (auto v = m.get("lookahead"); v && r.lookahead >= r.safety_radius + r.body_radius)
      v->fail("expected a lookahead below r_s + body_radius = " + fmt(r.safety_radius + r.body_radius) +
              " m: the controlled point would lie outside the robot's footprint and its safety disc");
  }
  if (r.model == RobotModel::DoubleIntegrator) r.max_acceleration = m.positive("max_acceleration", r.max_acceleration);
  if (auto v = m.get("noise")) {
    YamlMap noise(*v);
    if ((velocity_noise_ = noise.get("velocity"))) r.velocity_noise = velocity_noise_->at_least(0.0);
    if ((position_noise_ = noise.get("position"))) r.position_noise = position_noise_->at_least(0.0);
    noise.finish();
  }
  if (auto v = m.get("latency_steps")) latency_ = *v;
  if (auto v = m.get("dropout")) {
    r.dropout = v->at_least(0.0);
    if (r.dropout >= 1.0) v->fail("expected a probability below 1 (1 would never let a command through), got " + v->shown());
  }
}

Tube SceneReader::read_tube(const YamlValue& v, const RobotParams& robots, Walls& walls) {
  YamlMap m(v);
  const bool closed = m.get("closed") ? m.get("closed")->boolean() : false;
  const Curve curve = read_curve(m.require("curve", "a list of pieces: line, arc, polyline, spline, parametric"), closed);
  WidthProfile upper, lower;
  const auto radius = m.get("radius");
  if (radius && (m.has("upper") || m.has("lower")))
    m.value().fail("give either radius (symmetric) or upper and lower, not both");
  if (radius) {
    upper = lower = read_width(*radius, curve);
  } else {
    upper = read_width(m.require("upper", "the upper width r_u(l), or give radius"), curve);
    lower = read_width(m.require("lower", "the lower width r_d(l), or give radius"), curve);
  }
  m.finish();
  Tube tube(curve, upper, lower);
  if (closed) {
    const double gap = std::max(std::abs(tube.r_u(0.0).value - tube.r_u(tube.length() - 1e-12).value),
                                std::abs(tube.r_d(0.0).value - tube.r_d(tube.length() - 1e-12).value));
    if (gap > kJoinTolerance)
      v.fail("on a closed tube the widths must meet again at l = L: they differ by " + fmt(gap) + " m");
  }
  for (double l : tube.samples(kExpressionStep)) {
    const double rc = tube.r_c(l).value;
    if (rc <= robots.safety_radius)
      v.fail("the tube is too narrow for the robots at l = " + fmt(l) + " m " + fmt(tube.frame(l).point) +
             ": its cross-section radius r_c = " + fmt(rc) + " m is not larger than r_s = " +
             fmt(robots.safety_radius) + " m");
  }
  walls = Walls(tube);
  if (const auto why = regularity_violation(tube, walls)) {
    // An open curve whose ends meet (an ellipse left open) crosses itself at C(0) = C(L): say what it meant.
    const Vec2 start = curve.frame(0.0).point, end = curve.frame(curve.length()).point;
    if (!closed && (start - end).norm() <= kEndsMeetTolerance)
      v.fail(*why + "; the curve ends where it starts, " + fmt(start) + ": for a ring, add closed: true to the tube");
    v.fail(*why);
  }
  return tube;
}

Curve SceneReader::read_curve(const YamlValue& v, bool closed) {
  std::vector<CurvePiece> pieces;
  CurveEnd end;
  Vec2 first_point = Vec2::Zero(), first_tangent = Vec2::Zero();
  for (const YamlValue& item : bounded_items(v, 1)) {
    std::vector<CurvePiece> more = read_piece(item, end);
    const CurveFrame start = more.front().frame(0.0);
    if (!pieces.empty()) {
      const double gap = (start.point - end.point).norm();
      if (gap > kJoinTolerance)
        item.fail("starts at " + fmt(start.point) + " but the previous piece ends at " + fmt(end.point) +
                  ": the pieces of the curve must join");
      const double turn = std::abs(std::atan2(cross(end.tangent, start.tangent), end.tangent.dot(start.tangent)));
      if (turn > kJoinAngleTolerance)
        item.fail("the tangent turns by " + fmt(degrees(turn)) +
                  " degrees where this piece joins the previous one: the generating curve must be C^1 "
                  "(match the end slopes, or round the corner with an arc)");
    } else {
      first_point = start.point;
      first_tangent = start.tangent;
    }
    for (CurvePiece& p : more) {
      if (p.length() <= kJoinTolerance) item.fail("has zero length");
      pieces.push_back(std::move(p));
    }
    if (static_cast<long>(pieces.size()) > kMaxPieces)
      item.fail("the curve has more than " + std::to_string(kMaxPieces) + " pieces (splines and polylines count each segment)");
    double length = 0.0;
    for (const CurvePiece& p : pieces) length += p.length();
    if (length > limits_.max_tube_length)
      item.fail("the curve is " + fmt(length) + " m long by here, more than the " + fmt(limits_.max_tube_length) +
                " m a tube may be");
    const CurveFrame last = pieces.back().frame(pieces.back().length());
    end = {true, last.point, last.tangent};
  }
  if (closed) {
    const double gap = (end.point - first_point).norm();
    const double turn = std::abs(std::atan2(cross(end.tangent, first_tangent), end.tangent.dot(first_tangent)));
    if (gap > kJoinTolerance)
      v.fail("the tube is closed but its curve ends at " + fmt(end.point) + ", not at its start " + fmt(first_point));
    if (turn > kJoinAngleTolerance)
      v.fail("the tube is closed but its curve's tangent turns by " + fmt(degrees(turn)) +
             " degrees where its end meets its start: a loop must close C^1");
  }
  return Curve(std::move(pieces), closed);
}

std::vector<CurvePiece> SceneReader::read_piece(const YamlValue& v, CurveEnd& end) {
  YamlMap outer(v);
  const std::string kind = outer.one_of({"line", "arc", "polyline", "spline", "parametric"}, "curve piece");
  YamlMap m(*outer.get(kind));
  outer.finish();
  std::vector<CurvePiece> pieces;
  if (kind == "line") pieces = read_line(m, end);
  else if (kind == "arc") pieces = read_arc(m, end);
  else if (kind == "polyline") pieces = read_polyline(m);  // starts at its first point
  else if (kind == "spline") pieces = read_spline(m);      // likewise
  else pieces = read_parametric(m);
  m.finish();
  return pieces;
}

Vec2 SceneReader::start_point(YamlMap& m, const CurveEnd& end, const std::string& piece) {
  if (auto from = m.get("from")) return bounded_point(*from);
  if (!end.defined) m.value().fail("the first piece of the curve needs 'from': the " + piece + "'s start point [x, y]");
  return end.point;
}

std::vector<CurvePiece> SceneReader::read_line(YamlMap& m, CurveEnd& end) {
  const Vec2 from = start_point(m, end, "line");
  if (m.has("to") && m.has("length")) m.value().fail("give either 'to' or 'length', not both");
  if (auto to = m.get("to")) {
    const Vec2 p = bounded_point(*to);
    if ((p - from).norm() <= kJoinTolerance) to->fail("the line ends where it starts, " + fmt(from) + ": zero length");
    return {CurvePiece::line(from, p)};
  }
  const YamlValue length = m.require("length", "'to' [x, y] or 'length' in metres");
  Vec2 t = end.tangent;
  if (auto h = m.get("heading")) t = heading(*h);
  else if (!end.defined) m.value().fail("a first line given by 'length' needs 'heading' (degrees from +x)");
  return {CurvePiece::line(from, from + bounded_length(length) * t)};
}

std::vector<CurvePiece> SceneReader::read_arc(YamlMap& m, CurveEnd& end) {
  const Vec2 from = start_point(m, end, "arc");
  Vec2 t = end.tangent;
  if (auto h = m.get("heading")) t = heading(*h);
  else if (!end.defined) m.value().fail("a first arc needs 'heading': its start direction in degrees from +x");
  const double radius = bounded_length(m.require("radius", "the arc's radius in metres"));
  const YamlValue angle_v = m.require("angle", "the turn in degrees, positive to the left (counter-clockwise)");
  const double angle = angle_v.number();
  if (angle == 0.0 || std::abs(angle) > 360.0) angle_v.fail("expected a turn in degrees, non-zero and at most 360 in size, got " + angle_v.shown());
  const Vec2 n = rotate_ccw(t);
  const Vec2 center = angle > 0.0 ? Vec2(from + radius * n) : Vec2(from - radius * n);
  const Vec2 radial = (from - center) / radius;
  return {CurvePiece::arc(center, radius, std::atan2(radial.y(), radial.x()), radians(angle))};
}

std::vector<CurvePiece> SceneReader::read_polyline(YamlMap& m) {
  const YamlValue points_v = m.require("points", "a list of at least two points [x, y]");
  std::vector<Vec2> p;
  for (const YamlValue& item : bounded_items(points_v, 2)) p.push_back(bounded_point(item));
  const double r = m.get("corner_radius") ? m.get("corner_radius")->at_least(0.0) : 0.0;
  if (r > kMaxCoordinate) m.get("corner_radius")->fail("expected at most " + fmt(kMaxCoordinate) + " m");
  for (size_t k = 0; k + 1 < p.size(); ++k)
    if ((p[k + 1] - p[k]).norm() <= kJoinTolerance)
      points_v.items()[k + 1].fail("repeats the previous point " + fmt(p[k]) + ": degenerate polyline");
  // Round each corner with an arc of radius r tangent to both segments.
  std::vector<CurvePiece> out;
  Vec2 cursor = p[0];
  std::vector<double> cut(p.size(), 0.0);  // length taken off each side of corner k
  for (size_t k = 1; k + 1 < p.size(); ++k) {
    const Vec2 a = (p[k] - p[k - 1]).normalized(), b = (p[k + 1] - p[k]).normalized();
    const double turn = std::atan2(cross(a, b), a.dot(b));
    if (std::abs(turn) <= kJoinAngleTolerance) continue;
    if (r == 0.0)
      points_v.items()[k].fail("the polyline turns by " + fmt(degrees(turn)) +
                               " degrees here: give corner_radius so the curve is C^1");
    cut[k] = r * std::tan(std::abs(turn) / 2.0);
  }
  for (size_t k = 0; k + 1 < p.size(); ++k)
    if (cut[k] + cut[k + 1] > (p[k + 1] - p[k]).norm() + kJoinTolerance)
      points_v.items()[k + 1].fail("corner_radius " + fmt(r) + " m is too large for the segment from " +
                                   fmt(p[k]) + " to " + fmt(p[k + 1]));
  for (size_t k = 1; k < p.size(); ++k) {
    const Vec2 a = (p[k] - p[k - 1]).normalized();
    const Vec2 before = p[k] - cut[k] * a;
    if ((before - cursor).norm() > kJoinTolerance) out.push_back(CurvePiece::line(cursor, before));
    cursor = before;
    if (cut[k] == 0.0) continue;
    const Vec2 b = (p[k + 1] - p[k]).normalized();
    const double turn = std::atan2(cross(a, b), a.dot(b));
    const Vec2 n = rotate_ccw(a);
    const Vec2 center = turn > 0.0 ? Vec2(before + r * n) : Vec2(before - r * n);
    const Vec2 radial = (before - center) / r;
    out.push_back(CurvePiece::arc(center, r, std::atan2(radial.y(), radial.x()), turn));
    cursor = p[k] + cut[k] * b;
  }
  return out;
}

std::vector<CurvePiece> SceneReader::read_spline(YamlMap& m) {
  const YamlValue points_v = m.require("points", "a list of at least two points [x, y]");
  std::vector<Vec2> p;
  const std::vector<YamlValue> items = bounded_items(points_v, 2);
  for (const YamlValue& item : items) p.push_back(bounded_point(item));
  const std::string form = m.get("form") ? m.get("form")->choice({"y_of_x", "parametric"}) : "y_of_x";
  if (form == "y_of_x") {
    for (size_t k = 1; k < p.size(); ++k)
      if (!(p[k].x() > p[k - 1].x()))
        items[k].fail("x must increase from point to point in a spline y(x) (x = " + fmt(p[k].x()) +
                      " after " + fmt(p[k - 1].x()) + "); use form: parametric for other curves");
    std::optional<double> s0, s1;
    if (auto slopes = m.get("slopes")) {
      const std::vector<YamlValue> s = slopes->items(2);
      if (s.size() != 2) slopes->fail("expected [start, end] slopes dy/dx");
      s0 = s[0].number();
      s1 = s[1].number();
    }
    return spline_y_of_x(p, s0, s1);
  }
  for (size_t k = 1; k < p.size(); ++k)
    if ((p[k] - p[k - 1]).norm() <= kJoinTolerance)
      items[k].fail("repeats the previous point " + fmt(p[k - 1]) + ": degenerate spline knots");
  std::optional<Vec2> t0, t1;
  if (auto tangents = m.get("tangents")) {
    const std::vector<YamlValue> t = tangents->items(2);
    if (t.size() != 2) tangents->fail("expected [start, end] directions, each [x, y]");
    for (int k = 0; k < 2; ++k) {
      const Vec2 d = bounded_point(t[k]);
      if (d.norm() == 0.0) t[k].fail("a direction cannot be [0, 0]");
      (k == 0 ? t0 : t1) = d.normalized();
    }
  }
  return spline_parametric(p, t0, t1);
}

std::vector<CurvePiece> SceneReader::read_parametric(YamlMap& m) {
  const YamlValue xv = m.require("x", "an expression in s, such as \"10 * cos(s)\"");
  const YamlValue yv = m.require("y", "an expression in s, such as \"10 * sin(s)\"");
  const YamlValue range = m.require("s", "the parameter range [s0, s1]");
  const std::vector<YamlValue> sr = range.items(2);
  if (sr.size() != 2) range.fail("expected [s0, s1]");
  const double s0 = sr[0].number(), s1 = sr[1].number();
  if (!(s1 > s0)) range.fail("expected s1 > s0, got [" + fmt(s0) + ", " + fmt(s1) + "]");
  const long segments = m.get("segments") ? m.get("segments")->integer(1, kMaxPieces) : kDefaultParametricSegments;
  auto compile = [](const YamlValue& v) {
    try {
      return Expression(v.text(), "s", {{"pi", std::numbers::pi}, {"e", std::numbers::e}});
    } catch (const ExpressionError& e) {
      v.fail(std::string("bad expression: ") + e.what(), expression_column(v, e));
    }
  };
  const Expression fx = compile(xv), fy = compile(yv);
  auto at = [&](double s) {
    const Vec2 p(fx(s), fy(s));
    if (!p.allFinite()) m.value().fail("the curve is not finite at s = " + fmt(s) + ": " + fmt(p));
    if (p.cwiseAbs().maxCoeff() > kMaxCoordinate)
      m.value().fail("the curve leaves the " + fmt(kMaxCoordinate) + " m around the origin at s = " + fmt(s) + ": " + fmt(p));
    return p;
  };
  const double ds = (s1 - s0) / static_cast<double>(segments);
  const double h = kDerivativeStep * (s1 - s0);
  std::vector<CurvePiece> out;
  Vec2 p0 = at(s0), m0 = (at(s0 + h) - at(s0 - h)) / (2.0 * h);
  for (long k = 1; k <= segments; ++k) {
    const double s = s0 + ds * static_cast<double>(k);
    const Vec2 p1 = at(s), m1 = (at(s + h) - at(s - h)) / (2.0 * h);
    if (m1.norm() == 0.0 || m0.norm() == 0.0)
      m.value().fail("the curve stops (zero speed) near s = " + fmt(s) + ": it must be regular");
    out.push_back(CurvePiece::hermite(p0, ds * m0, p1, ds * m1));
    p0 = p1;
    m0 = m1;
  }
  return out;
}

double SceneReader::read_position(const YamlValue& v, const Curve& curve) {
  if (v.is_scalar()) {
    const double l = v.number();
    if (l < 0.0 || l > curve.length() + kJoinTolerance)
      v.fail("the position l = " + fmt(l) + " m is not on the tube, whose length is " + fmt(curve.length()) + " m");
    return l;
  }
  YamlMap m(v);
  const std::string axis = m.one_of({"x", "y"}, "position");
  const YamlValue target = *m.get(axis);
  m.finish();
  const double value = target.number();
  const auto l = curve.first_crossing(axis == "x" ? 0 : 1, value);
  if (!l) target.fail("the curve never reaches " + axis + " = " + fmt(value));
  return *l;
}

Vec2 SceneReader::read_point(const YamlValue& v, const Curve& curve) {
  if (v.is_sequence()) return bounded_point(v);
  YamlMap m(v);
  const double l = read_position(m.require("on_curve", "a position on the curve: l in metres or {x: ...}"), curve);
  const Vec2 offset = m.get("offset") ? bounded_point(*m.get("offset")) : Vec2::Zero();
  m.finish();
  return curve.point(l) + offset;
}

// Named pieces: each goes from the width the previous one ended at to its own, by its shape, up to `to`
// (the last one up to the exit by default); the first is constant and sets the width at the entrance.
WidthProfile SceneReader::read_width_pieces(const YamlValue& v, const Curve& curve) {
  const std::vector<std::pair<std::string, WidthShape>> names = {
      {"constant", WidthShape::Constant}, {"linear", WidthShape::Linear}, {"cosine", WidthShape::Cosine},
      {"smoothstep", WidthShape::Smoothstep}, {"smootherstep", WidthShape::Smootherstep}};
  std::vector<std::string> kinds;
  for (const auto& [name, shape] : names) kinds.push_back(name);
  std::vector<double> at = {0.0}, r;
  std::vector<WidthShape> shapes;
  const std::vector<YamlValue> items = bounded_items(v, 1);
  for (size_t k = 0; k < items.size(); ++k) {
    YamlMap piece(items[k]);
    const std::string name = piece.one_of(kinds, "width piece");
    const YamlValue value = *piece.get(name);
    const double width = bounded_length(value);
    if (!(width > 0.0)) value.fail("a width must be positive, got " + value.shown());
    const WidthShape shape = std::find_if(names.begin(), names.end(), [&](const auto& n) { return n.first == name; })->second;
    if (k == 0) {
      if (shape != WidthShape::Constant)
        items[k].fail("the first piece must be constant: {constant: R, to: ...} sets the width at the entrance, "
                      "and each later piece goes from the width before it to its own");
      r.push_back(width);  // at l = 0: the constant first piece's width
    } else if (shape == WidthShape::Constant && std::abs(width - r.back()) > kJoinTolerance) {
      value.fail("a constant piece keeps the width it starts with, " + fmt(r.back()) + " m, not " + fmt(width) +
                 " m: use linear, cosine, smoothstep or smootherstep to change it");
    }
    const std::optional<YamlValue> to = piece.get("to");
    const double end = to ? read_position(*to, curve) : curve.length();
    if (!to && k + 1 < items.size()) items[k].fail("missing field 'to' (where this piece ends: l in metres, or {x: ...}); only the last piece may leave it out, to end at the exit");
    piece.finish();
    if (!(end > at.back()))
      (to ? *to : items[k]).fail("pieces must move along the tube: this one ends at l = " + fmt(end) + " m, not after l = " + fmt(at.back()) + " m");
    at.push_back(end);
    r.push_back(width);
    shapes.push_back(shape);
  }
  return WidthProfile::shaped(std::move(at), std::move(r), std::move(shapes));
}

WidthProfile SceneReader::read_width(const YamlValue& v, const Curve& curve) {
  if (v.is_scalar()) return WidthProfile::constant(bounded_length(v));
  YamlMap m(v);
  const std::string kind = m.one_of({"piecewise", "table", "expression", "pieces"}, "width form");
  const YamlValue body = *m.get(kind);
  m.finish();
  if (kind == "pieces") return read_width_pieces(body, curve);
  if (kind == "expression") {
    Expression r = [&] {
      try {
        return Expression(body.text(), "l", {{"L", curve.length()}, {"pi", std::numbers::pi}, {"e", std::numbers::e}});
      } catch (const ExpressionError& e) {
        body.fail(std::string("bad expression: ") + e.what(), expression_column(body, e));
      }
    }();
    const long n = std::clamp(static_cast<long>(std::ceil(curve.length() / kExpressionStep)), 16L, kMaxExpressionSamples);
    const double step = curve.length() / static_cast<double>(n), h = kDerivativeStep * curve.length();
    std::vector<double> values(n + 1), slopes(n + 1);
    for (long k = 0; k <= n; ++k) {
      const double l = step * static_cast<double>(k);
      values[k] = r(l);
      slopes[k] = (r(l + h) - r(l - h)) / (2.0 * h);
      if (!std::isfinite(values[k]) || !std::isfinite(slopes[k]))
        body.fail("the width is not finite at l = " + fmt(l) + " m");
      if (values[k] <= 0.0) body.fail("the width must be positive, but is " + fmt(values[k]) + " m at l = " + fmt(l) + " m");
      if (values[k] > kMaxCoordinate) body.fail("the width must be at most " + fmt(kMaxCoordinate) + " m, but is " + fmt(values[k]) + " m at l = " + fmt(l) + " m");
    }
    return WidthProfile::sampled(0.0, step, std::move(values), std::move(slopes));
  }
  std::vector<double> at, r;
  for (const YamlValue& item : bounded_items(body, 2)) {
    YamlMap knot(item);
    const YamlValue pos = knot.require("at", "a position: l in metres, or {x: ...}");
    const double l = read_position(pos, curve);
    const YamlValue rv = knot.require("r", "the width in metres at this position");
    const double value = rv.number();
    if (!(value > 0.0)) rv.fail("a width must be positive, got " + rv.shown());
    if (value > kMaxCoordinate) rv.fail("a width must be at most " + fmt(kMaxCoordinate) + " m, got " + rv.shown());
    knot.finish();
    if (!at.empty() && !(l > at.back()))
      pos.fail("positions must increase along the tube: l = " + fmt(l) + " m after l = " + fmt(at.back()) + " m");
    at.push_back(l);
    r.push_back(value);
  }
  return kind == "piecewise" ? WidthProfile::piecewise(at, r) : WidthProfile::table(at, r);
}

void SceneReader::read_placement(const YamlValue& v, Scene& s) {
  int block = -1;
  for (const YamlValue& item : v.items(1)) {
    ++block;
    YamlMap outer(item);
    const std::string kind = outer.one_of({"grid", "positions", "random"}, "placement");
    const YamlValue body = *outer.get(kind);
    double jitter = 0.0;  // [m] seeded offsets, applied below
    std::optional<YamlValue> jitter_v = outer.get("jitter");
    if (jitter_v) {
      jitter = jitter_v->at_least(0.0);
      if (jitter >= s.robots.safety_radius)
        jitter_v->fail("expected a jitter below r_s = " + fmt(s.robots.safety_radius) +
                       " m (an offset in metres of at most this much per robot), got " + jitter_v->shown());
    }
    outer.finish();
    std::vector<Vec2> placed;
    std::vector<double> placed_l;  // [m] their l where the placement knows it (random)
    bool follows_seed = jitter > 0.0;
    if (kind == "positions") {
      if (body.is_sequence())
        check_robot_budget(body, static_cast<double>(body.node().size() + s.robot_count()), limits_.max_robots);
      for (const YamlValue& p : bounded_items(body, 1)) {
        placed.push_back(read_point(p, s.tube.curve()));
        robot_origin_.push_back(p);
      }
    } else if (kind == "grid") {
      YamlMap m(body);
      m.reject_unknown({"origin", "centre", "rows", "columns", "spacing"});
      GridBlock g;
      // Columns run along +x and rows along +y from the origin, the robot of column 0, row 0 (the block's
      // lowest x and y); or the block is placed by its centre.
      if (m.has("origin") && m.has("centre"))
        m.get("centre")->fail("give either origin (the first robot's centre) or centre (the block's), not both");
      const std::optional<YamlValue> centre = m.get("centre");
      const YamlValue at = centre ? *centre : m.require("origin", "the first robot's centre [x, y], or the block's centre as centre: [x, y]");
      const Vec2 given = read_point(at, s.tube.curve());
      g.rows = m.require("rows", "robots along y").integer(1, kMaxRobots);
      g.columns = m.require("columns", "robots along x").integer(1, kMaxRobots);

      const YamlValue sp = m.require("spacing", "[dx, dy] in metres, or one number for both");
      if (sp.is_sequence() && sp.node().size() != 2)
        sp.fail("expected a number (the same spacing along x and y) or a pair [dx, dy] in metres, got a list of " +
                std::to_string(sp.node().size()));
      g.spacing = sp.is_scalar() ? Vec2(bounded_length(sp), bounded_length(sp)) : bounded_point(sp);
      if (!(g.spacing.x() > 0.0 && g.spacing.y() > 0.0)) sp.fail("spacings must be positive");
      m.finish();
      g.origin = centre ? Vec2(given - 0.5 * Vec2(g.spacing.x() * static_cast<double>(g.columns - 1),
                                                  g.spacing.y() * static_cast<double>(g.rows - 1)))
                        : given;
      const double total = static_cast<double>(g.rows) * static_cast<double>(g.columns) + s.robot_count();
      check_robot_budget(body, total, limits_.max_robots);
      placed = grid_positions(g);
      robot_origin_.insert(robot_origin_.end(), placed.size(), body);
    } else {
      YamlMap m(body);
      RandomBlock r;
      const YamlValue count = m.require("count", "how many robots");
      r.count = count.integer(1, std::numeric_limits<long>::max());
      check_robot_budget(count, static_cast<double>(r.count) + s.robot_count(), limits_.max_robots);
      r.l_from = m.get("from") ? read_position(*m.get("from"), s.tube.curve()) : 0.0;
      r.l_to = m.get("to") ? read_position(*m.get("to"), s.tube.curve()) : s.tube.length();
      if (!(r.l_to > r.l_from)) body.fail("expected from < to along the tube");
      // Random sequential placement jams at 54.7 % of the area covered (Feder 1980) and slows down long
      // before; kRandomCoverage bounds the attempts it takes.
      double area = 0.0;  // of the stretch, by Gauss-Legendre over cells of at most a metre
      const int cells = static_cast<int>(std::ceil(r.l_to - r.l_from));
      for (int k = 0; k < cells; ++k)
        area += gauss5([&](double l) { return s.tube.r_u(l).value + s.tube.r_d(l).value; },
                       r.l_from + (r.l_to - r.l_from) * k / cells, r.l_from + (r.l_to - r.l_from) * (k + 1) / cells);
      const double fits = kRandomCoverage * area / (std::numbers::pi * s.robots.safety_radius * s.robots.safety_radius);
      if (static_cast<double>(r.count) > fits)
        count.fail(std::to_string(r.count) + " discs of radius r_s cannot fit between l = " + fmt(r.l_from) + " and " +
                   fmt(r.l_to) + " m at random: its area of about " + fmt(area) + " m^2 holds at most " +
                   std::to_string(static_cast<long>(fits)) + " (random placement covers at most " + fmt(100 * kRandomCoverage) +
                   " % of it; a grid packs denser)");
      follows_seed = !m.has("seed");
      r.seed = m.get("seed") ? static_cast<std::uint64_t>(m.get("seed")->integer(0, 1L << 53)) : s.simulation.seed;
      m.finish();
      check_work_per_step(s, static_cast<double>(r.count + s.robot_count()), count);  // before placing them
      placed = random_positions(s.tube, s.walls, r, s.robots.safety_radius, s.initial_positions, &placed_l);
      if (static_cast<long>(placed.size()) < r.count)
        body.fail("could place only " + std::to_string(placed.size()) + " of " + std::to_string(r.count) +
                  " non-overlapping robots between l = " + fmt(r.l_from) + " and " + fmt(r.l_to) + " m");
      robot_origin_.insert(robot_origin_.end(), placed.size(), body);
    }
    // Each block its own stream, from the scene's seed and the block's index: adding a block leaves the
    // offsets of the others as they were.
    if (jitter > 0.0) jitter_positions(placed, jitter, s.simulation.seed * 1000003u + static_cast<std::uint64_t>(block));
    robot_jitter_.resize(robot_origin_.size(), jitter);
    s.placement_follows_seed.push_back(follows_seed || jitter > 0.0);
    s.initial_positions.insert(s.initial_positions.end(), placed.begin(), placed.end());
    placed_l.resize(placed.size(), NAN);  // grids and lists: their robots' l is found at the check
    s.placement_l.insert(s.placement_l.end(), placed_l.begin(), placed_l.end());
  }
}

void SceneReader::check_work_per_step(const Scene& s, double robots, const YamlValue& at) const {
  // Kernel evaluations a step may take, from above: each robot's KDE sums over the robots within
  // kde_cutoff h (all of them when exact), and the L2 error's quadrature, 16 points per cell of 2h over
  // the whole tube, sums over those within 6h (an output step does both). No more robots fit in a disc
  // of radius R than discs of radius r_s pack into it (0.907 of its area).
  const double n = robots, h = s.controller.h, rs = s.robots.safety_radius;
  auto within = [&](double radius) { return std::min(n, 0.907 * (radius / rs) * (radius / rs) + 1.0); };
  const ControllerParams& c = s.controller;
  const double kde = c.type == ControllerType::Baseline        ? 0.0
                     : c.type == ControllerType::Decentralized ? n * within(c.sensing_radius)
                                                               : n * (c.kde_cutoff > 0.0 ? within(c.kde_cutoff * h) : n);
  double widest = 0.0;
  for (double l : s.tube.samples(s.tube.length() / 1000.0))
    widest = std::max(widest, s.tube.r_u(l).value + s.tube.r_d(l).value);
  const double cells = std::ceil(s.tube.length() / (2.0 * h)) * std::ceil(widest / (2.0 * h));
  const double quadrature = 16.0 * cells * within(kErrorCutoff * h);
  if (kde + quadrature <= kMaxKernelEvaluations) return;
  std::ostringstream why;
  why.precision(3);
  why << "h = " << h << " m with " << static_cast<long>(robots) << " robots makes a step take up to " << kde + quadrature
      << " kernel evaluations (the density error's quadrature " << quadrature << ", the KDE at the robots " << kde
      << "), more than the " << kMaxKernelEvaluations << " a step may take: ";
  if (quadrature >= kde)  // its cells shrink as h^2
    why << "expected h of at least about " << h * std::sqrt(quadrature / kMaxKernelEvaluations) << " m here";
  else
    why << "expected fewer robots, a kde_cutoff (the KDE sums over every robot when exact) or a smaller h";
  (bandwidth_ ? *bandwidth_ : at).fail(why.str());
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

void SceneReader::check_controller(const Scene& s) const {
  const ControllerParams& c = s.controller;
  if (c.type != ControllerType::Decentralized) return;
  const YamlValue& at = *controller_type_;
  if (report_lifetime_ && c.report_lifetime < s.simulation.dt)
    report_lifetime_->fail("expected at least one step (dt = " + fmt(s.simulation.dt) + " s), got " +
                           report_lifetime_->shown());
  // Each robot keeps a report of every robot, and hop_steps steps of tables are in flight.
  const double n = s.robot_count(), bytes = consensus_bytes(n, c.hop_steps);
  if (bytes > kMaxConsensusBytes)
    at.fail("decentralized: each of the " + std::to_string(s.robot_count()) + " robots keeps a report of every robot, " +
std::to_string(c.hop_steps) + (c.hop_steps == 1 ? " step" : " steps") + " of them in flight: " + fmt(bytes / 1e9) + " GB, more than the " +
            fmt(kMaxConsensusBytes / 1e9) + " GB allowed: expected fewer robots or fewer hop_steps");
  // Each robot merges each neighbour's table (N reports) every step; no more robots fit within comm_radius
  // than safety discs pack into it.
  const double rs = s.robots.safety_radius, reach = c.comm_radius / rs;
  const double merges = n * std::min(n, 0.907 * reach * reach + 1.0) * n;
  if (merges > kMaxKernelEvaluations)
    (comm_radius_ ? *comm_radius_ : at)
        .fail("decentralized: " + std::to_string(s.robot_count()) + " robots merging the tables of their neighbours " +
              "within comm_radius = " + fmt(c.comm_radius) + " m take up to " + fmt(merges) +
              " report merges a step, more than the " + fmt(kMaxKernelEvaluations) +
              " a step may take: expected fewer robots or a smaller comm_radius");
}

// A 2-D Gaussian draw beyond 6 sigma in norm: exp(-18) = 1.5e-8 of them (such a draw is a runtime fault).
constexpr double kNoiseReach = 6.0;

// What Box2D and the tube can represent, before anything runs: each limit with its reason (the physics
// would otherwise clip or freeze the motion without a word).
void SceneReader::check_physics(const Scene& s) const {
  const double dt = s.simulation.dt, v_max = s.controller.v_max;
  if (v_max * dt > kMaxStepTranslation)  // the defaults are far below: one of the two was given
    (v_max_ ? *v_max_ : *dt_)
        .fail("v_max x dt = " + fmt(v_max * dt) + " m a step, more than the " + fmt(kMaxStepTranslation) +
              " m Box2D moves a body in one step (b2_maxTranslation), so robots would move slower than commanded: "
              "expected v_max at most " + fmt(kMaxStepTranslation / dt) + " m/s at dt = " + fmt(dt) + " s, or a smaller dt");
  if (s.robots.model == RobotModel::Unicycle && s.robots.max_turn_rate * dt > kMaxStepRotation)
    (max_turn_rate_ ? *max_turn_rate_ : *dt_)
        .fail("max_turn_rate x dt = " + fmt(s.robots.max_turn_rate * dt) + " rad a step, more than the " +
              fmt(kMaxStepRotation) + " rad Box2D turns a body in one step (b2_maxRotation): expected max_turn_rate at "
              "most " + fmt(kMaxStepRotation / dt) + " rad/s at dt = " + fmt(dt) + " s, or a smaller dt");
  const double sigma_v = s.robots.velocity_noise;
  if ((v_max + kNoiseReach * sigma_v) * dt > kMaxStepTranslation)
    velocity_noise_->fail("(v_max + " + fmt(kNoiseReach) + " sigma) x dt = " + fmt((v_max + kNoiseReach * sigma_v) * dt) +
                          " m a step, more than the " + fmt(kMaxStepTranslation) + " m Box2D moves a body in one step "
                          "(b2_maxTranslation): expected a velocity noise of at most " +
                          fmt((kMaxStepTranslation / dt - v_max) / kNoiseReach) + " m/s");
  // The narrowest half width the swarm meets, from the sampled cross-sections.
  double narrowest = std::numeric_limits<double>::infinity(), at = 0.0;
  double widest = 0.0;
  for (double l : s.tube.samples(std::min(0.05, s.tube.length() / 64.0))) {
    const double rc = s.tube.r_c(l).value;
    if (rc < narrowest) narrowest = rc, at = l;
    widest = std::max(widest, rc);
  }
  if (s.robots.body_radius >= narrowest && body_radius_)
    body_radius_->fail("a body of radius " + fmt(s.robots.body_radius) + " m cannot pass the tube's narrowest " +
                       "cross-section, of half width r_c = " + fmt(narrowest) + " m at l = " + fmt(at) +
                       " m, without touching its walls: expected a body_radius below it");
  if (s.robots.position_noise > 2.0 * widest)
    position_noise_->fail("a position noise of " + fmt(s.robots.position_noise) + " m is more than the tube's widest " +
                          "width, " + fmt(2.0 * widest) + " m: a robot's position would say nothing of where it is in "
                          "the tube; expected at most that");
  if (s.controller.h > s.tube.length() && h_)
    h_->fail("a bandwidth h = " + fmt(s.controller.h) + " m longer than the tube (" + fmt(s.tube.length()) +
                     " m) smooths the density estimate to one constant along it: expected h at most the tube's length");
}

void SceneReader::check_initial_swarm(const Scene& s) const {
  // Assumption 3: every safety disc inside the tube, and no two of them meeting.
  const double rs = s.robots.safety_radius;
  auto jittered = [&](int i) {
    const double j = robot_jitter_[static_cast<size_t>(i)];
    return j > 0.0 ? "; the placement's jitter of " + fmt(j) + " m moved it there: use a smaller jitter or another seed"
                   : std::string();
  };
  locate_swarm(s.tube, s.initial_positions, s.placement_l, [&](int i, const TubeLocation& loc) {
    const Vec2 p = s.initial_positions[i];
    const Curvilinear q = loc.q;
    const std::string who = "robot " + std::to_string(i) + " at " + fmt(p);
    if (!s.tube.contains(q) || (!s.tube.closed() && q.l >= s.tube.length()))
      robot_origin_[i].fail(who + " is outside the tube (Assumption 3)" + jittered(i));
    const double d = s.walls.distance(p);
    if (d <= rs)
      robot_origin_[i].fail(who + " is " + fmt(d) + " m from the wall: its safety disc of radius r_s = " +
                            fmt(rs) + " m must be inside the tube (Assumption 3)" + jittered(i));
  });
  // Bodies larger than their safety discs (body_radius > r_s, allowed to test a wrong r_s): Box2D needs
  // them apart and inside the walls at t = 0 too, or it pushes them out of each other in the first step.
  const double rb = s.robots.body_radius;
  if (rb > rs) {
    for (size_t i = 0; i < s.initial_positions.size(); ++i)
      if (const double d = s.walls.distance(s.initial_positions[i]); d <= rb)
        robot_origin_[i].fail("robot " + std::to_string(i) + " at " + fmt(s.initial_positions[i]) + " is " + fmt(d) +
                              " m from the wall: its body of radius " + fmt(rb) + " m crosses it at t = 0");
    if (const auto pair = first_overlap(s.initial_positions, 2.0 * rb)) {
      const auto [i, j] = *pair;
      robot_origin_[j].fail("the bodies of robots " + std::to_string(i) + " and " + std::to_string(j) + " overlap at t = 0: " +
                            "their centres are " + fmt((s.initial_positions[i] - s.initial_positions[j]).norm()) +
                            " m apart, less than 2 body_radius = " + fmt(2.0 * rb) + " m");
    }
  }
  if (const auto pair = first_overlap(s.initial_positions, 2.0 * rs)) {
    const auto [i, j] = *pair;
    const Vec2 a = s.initial_positions[i], b = s.initial_positions[j];
    robot_origin_[j].fail("robots " + std::to_string(i) + " at " + fmt(a) + " and " + std::to_string(j) + " at " +
                          fmt(b) + " overlap: their centres are " + fmt((a - b).norm()) +
                          " m apart, less than 2 r_s = " + fmt(2.0 * rs) + " m (Assumption 3)" + jittered(j));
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
