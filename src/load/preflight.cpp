#include "load/preflight.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include "engine/controllers/plugin.hpp"
#include "engine/density.hpp"
#include "engine/robot_model.hpp"
#include "engine/swarm.hpp"

namespace tubeswarm {

namespace {

constexpr double kMirrorTolerance = 1e-9;  // [m] robots this close to each other's mirror image are mirrored
constexpr long kMaxSamples = 20000;        // along the tube, so that the preflight's work is bounded
// Walls are polylines of chords: on a constant-width arc a robot at d_t = r_s sits up to about 2e-4 r_s
// nearer the chord than r_s. A ratio below 1 - this is a real slope, not the sampling.
constexpr double kSteepTolerance = 0.01;

}  // namespace

Preflight safety_preflight(const Scene& scene) {
  Preflight p;
  const Tube& tube = scene.tube;
  const double rs = scene.robots.safety_radius;
  const double step = std::max(rs / 4.0, tube.length() / static_cast<double>(kMaxSamples));
  p.narrowest_radius = INFINITY;
  for (double l : tube.samples(step)) {
    const CurveFrame f = tube.frame(l);
    const double ru = tube.r_u(l).value, rd = tube.r_d(l).value;
    p.narrowest_radius = std::min(p.narrowest_radius, 0.5 * (ru + rd));
    for (const bool upper : {true, false}) {
      const double lambda = upper ? ru - rs : -(rd - rs);  // d_t = r_s on this side
      if (upper ? lambda < -rd : lambda > ru) continue;     // the cross-section is too narrow for it
      const Vec2 centre = f.point + lambda * f.normal;
      const double ratio = scene.walls.distance(centre, rs) / rs;
      if (ratio < p.clearance_ratio) {
        p.clearance_ratio = ratio;
        p.clearance_l = l;
        p.clearance_at = centre;
        p.clearance_upper = upper;
      }
    }
  }

  // Mirrored pairs: robot j at robot i's <l, -lambda>, lambda != 0.
  std::set<std::pair<long long, long long>> seen;
  auto key = [](double l, double lambda) {
    return std::make_pair(std::llround(l / kMirrorTolerance), std::llround(lambda / kMirrorTolerance));
  };
  std::vector<TubeLocation> scratch;
  for (const TubeLocation& loc : located_swarm(scene, scratch)) {
    const Curvilinear q = loc.q;
    if (std::abs(q.lambda) <= kMirrorTolerance) continue;
    if (seen.count(key(q.l, -q.lambda))) ++p.mirrored_pairs;
    seen.insert(key(q.l, q.lambda));
  }

  std::ostringstream w;
  w.precision(4);
  const bool filtered = scene.safety.filter != SafetyFilter::None;
  if (p.clearance_ratio < 1.0 - kSteepTolerance && !filtered) {  // with the filter, d_w itself is kept
    w << "a robot held at d_t = r_s by the section barrier is " << p.clearance_ratio * rs << " m from the wall at l = "
      << p.clearance_l << " m (x = " << p.clearance_at.x() << ", y = " << p.clearance_at.y() << "), less than r_s = " << rs
      << " m: the walls are steep there, so ";
    if (scene.controller.tube_keeping == TubeKeeping::Section)
      w << "with tube_keeping: section robots can touch them; tube_keeping: euclidean keeps them off";
    else
      w << "tube_keeping: euclidean (in use) is what keeps robots off them";
    p.warnings.push_back(w.str());
    w.str("");
  }
  if (p.mirrored_pairs > 0 && p.narrowest_radius <= 2.0 * rs && !filtered) {
    w << p.mirrored_pairs << " robot pairs are placed exactly symmetric about the curve, and the tube narrows to r_c = "
      << p.narrowest_radius << " m <= 2 r_s: symmetric pairs can deadlock at the narrowing (knife-edge symmetry); "
      << "add jitter to the placement (robots.placement[i].jitter, metres) to break it";
    p.warnings.push_back(w.str());
    w.str("");
  }
  // A model slower than the flow the gains ask for: u1 alone asks k1 along the tube, and the barriers need
  // room above it; the robots then crawl and stall (a scene scaled for k1 = 2 on the GRITSbot's 0.2 m/s).
  const RobotParams& r = scene.robots;
  const double top = r.model == RobotModel::Unicycle ? std::min(r.max_speed, scene.controller.v_max) : scene.controller.v_max;
  if (top < scene.controller.k1)
    w << (r.model == RobotModel::Unicycle && r.max_speed < scene.controller.v_max ? "robots.max_speed" : "controller.v_max")
      << " = " << top << " m/s is below k1 = " << scene.controller.k1 << " m/s, the speed u1 alone asks along the tube "
      << "(model " << to_string(r.model) << "): the gains cannot be reached, and robots crawl and stall; scale k1, k2, "
      << "k3 and k4 to the robot (scenes/robotarium_annular.yaml does it for the GRITSbot)";
  if (!w.str().empty()) p.warnings.push_back(w.str());
  return p;
}

std::string describe(const Preflight& p, const Scene& scene) {
  std::ostringstream out;
  out.precision(4);
  out << "  safety: tube keeping " << to_string(scene.controller.tube_keeping) << ", u4 scaling ";
  const ControllerType type = scene.controller.type;
  if (type != ControllerType::FlowAdaptive && type != ControllerType::Decentralized)
    out << "not read (controller " << to_string(type) << " has no flow-adaptive u4)";
  else
    out << to_string(scene.controller.u4_scaling);
  if (scene.controller.u4_scaling == U4Scaling::Capped && (type == ControllerType::FlowAdaptive || type == ControllerType::Decentralized))
    out << " (|u4| <= " << scene.controller.u4_cap << " |u123|)";
  if (scene.safety.filter == SafetyFilter::BarrierCertificate)
    out << "; safety filter barrier_certificate (gamma = " << scene.safety.gamma(scene.simulation.dt)
        << " a step: d_ij > 2 r_s and the Euclidean wall distance > r_s kept whatever the controller commands)";
  else
    out << "; no safety filter: only the controller's own barriers keep the clearances";
  out << "\n  density: rho_hat ";
  switch (scene.controller.kde_method) {
    case KdeMethod::Exact: out << "summed over every pair (kde_method exact)"; break;
    case KdeMethod::Cutoff:
      out << "over the pairs within " << scene.controller.kde_cutoff << " h (kde_method cutoff; at most exp(-c^2/2) = "
          << std::exp(-0.5 * scene.controller.kde_cutoff * scene.controller.kde_cutoff) << " of the kernel mass left out)";
      break;
    case KdeMethod::Fast:
      out << "over the pairs within " << scene.controller.kde_cutoff << " h, four at a time (kde_method fast; each kernel "
          << "within " << kFastKernelError << " of exp's, at most exp(-c^2/2) = "
          << std::exp(-0.5 * scene.controller.kde_cutoff * scene.controller.kde_cutoff) << " of the mass left out)";
      break;
  }
  out << "\n  clearance at d_t = r_s: worst Euclidean / d_t = " << p.clearance_ratio << " at l = " << p.clearance_l
      << " m (x = " << p.clearance_at.x() << ", y = " << p.clearance_at.y() << ", " << (p.clearance_upper ? "upper" : "lower")
      << " side)\n";
  out << "  placement: " << p.mirrored_pairs << " pairs exactly symmetric about the curve; narrowest r_c = "
      << p.narrowest_radius << " m\n";
  for (const std::string& w : p.warnings) out << "  warning: " << w << "\n";
  return out.str();
}

std::string describe_scene(const Scene& s) {
  std::ostringstream out;
  out.precision(4);
  out << s.source << ": valid scene '" << s.name << "'\n";
  out << "  tube: " << (s.tube.closed() ? "closed loop" : "open") << ", length " << s.tube.length() << " m, area "
      << s.tube.area() << " m^2\n";
  const auto narrow = s.tube.narrow_sections(s.robots.safety_radius);
  out << "  narrow sections (r_s < r_c <= 2 r_s): " << narrow.size() << "\n";
  for (const NarrowSection& n : narrow) {
    const Vec2 p = s.tube.frame(n.at).point;
    out << "    l = " << n.from << " .. " << n.to << " m, narrowest r_c = " << n.min_radius << " m at l = " << n.at
        << " (x = " << p.x() << ", y = " << p.y() << ")\n";
  }
  out << "  robots: " << s.robot_count() << ", r_s = " << s.robots.safety_radius
      << " m, r_a = " << s.robots.avoidance_radius << " m, " << to_string(s.robots.model) << ", bodies of radius "
      << s.robots.body_radius << " m\n";
  if (s.inflow.on()) {  // robots.inflow, robots.recycle (docs/traffic.md)
    const InflowParams& in = s.inflow;
    out << "  arrivals: " << s.placed_count() << " placed, " << in.capacity << " ids reserved for arrivals";
    if (in.arrivals_on) {
      out << " (" << (in.arrivals == Arrivals::Regular ? "regular" : "poisson") << ", rate";
      for (const auto& [from, rate] : in.schedule) out << " " << rate << "/s from " << from << " s";
      out << ", until " << in.until << " s, " << (in.when_blocked == WhenBlocked::Defer ? "deferred" : "refused")
          << " when blocked)";
    }
    out << (in.recycle ? ", recycled at the exit" : "") << "; spawn line at l = " << in.at << " m, "
        << in.slots.size() << " slots " << in.clearance << " m apart\n";
  }
  if (!s.output.sections.empty()) {
    out << "  sections (flux, density, speed over " << s.output.section_length << " m):";
    for (double l : s.output.sections) out << " l = " << l << " m";
    out << "; flow measured from t = " << s.output.measure_from << " s\n";
  }
  out << "  controller: " << to_string(s.controller.type) << ", k1..k4 = " << s.controller.k1 << ", "
      << s.controller.k2 << ", " << s.controller.k3 << ", " << s.controller.k4 << ", h = " << s.controller.h
      << " m, v_max = " << s.controller.v_max << " m/s\n";
  if (s.controller.type == ControllerType::Decentralized)
    out << "    sensing within " << s.controller.sensing_radius << " m, messages within " << s.controller.comm_radius
        << " m, " << s.controller.hop_steps << " step(s) a hop, " << s.controller.message_loss << " of them lost, N "
        << (s.controller.known_n ? "known" : "counted") << ", reports kept " << s.controller.report_lifetime << " s\n";
  if (s.controller.type == ControllerType::Python)
    out << "    function " << s.controller.python_function << " of "
        << (s.controller.python_module.empty() ? "the Python caller" : s.controller.python_module) << "\n";
  if (s.controller.type == ControllerType::Plugin)
    out << "    plugin " << (s.controller.plugin ? s.controller.plugin->entry().name : "(not loaded)") << " from "
        << s.controller.plugin_path << "\n";
  out << "  simulation: " << s.simulation.duration << " s at dt = " << s.simulation.dt << " s (" << s.total_steps()
      << " steps), metrics every " << s.output.every << " steps\n";
  out << describe(safety_preflight(s), s);
  return out.str();
}

}  // namespace tubeswarm
