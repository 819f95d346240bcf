#include "load/work_budget.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/consensus.hpp"
#include "engine/density.hpp"
#include "load/scene_limits.hpp"

namespace tubeswarm::load {

void check_work_per_step(const Scene& s, double robots, const YamlValue& at, const std::optional<YamlValue>& bandwidth) {
  // Kernel evaluations a step may take, from above: each robot's KDE sums over the robots within
  // kde_cutoff h (all of them when exact), and the L2 error's quadrature, 16 points per cell of 2h over
  // the whole tube, sums over those within 6h (an output step does both). No more robots fit in a disc
  // of radius R than discs of radius r_s pack into it (kDiscPacking of its area).
  const double n = robots, h = s.controller.h, rs = s.robots.safety_radius;
  auto within = [&](double radius) { return std::min(n, kDiscPacking * (radius / rs) * (radius / rs) + 1.0); };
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
  (bandwidth ? *bandwidth : at).fail(why.str());
}

void check_controller(const Scene& s, const GivenFields& given) {
  const ControllerParams& c = s.controller;
  if (c.type != ControllerType::Decentralized) return;
  const YamlValue& at = *given.controller_type;
  if (given.report_lifetime && c.report_lifetime < s.simulation.dt)
    given.report_lifetime->fail("expected at least one step (dt = " + fmt(s.simulation.dt) + " s), got " +
                           given.report_lifetime->shown());
  // Each robot keeps a report of every robot, and hop_steps steps of tables are in flight.
  const double n = s.robot_count(), bytes = consensus_bytes(n, c.hop_steps);
  if (bytes > kMaxConsensusBytes)
    at.fail("decentralized: each of the " + std::to_string(s.robot_count()) + " robots keeps a report of every robot, " +
std::to_string(c.hop_steps) + (c.hop_steps == 1 ? " step" : " steps") + " of them in flight: " + fmt(bytes / 1e9) + " GB, more than the " +
            fmt(kMaxConsensusBytes / 1e9) + " GB allowed: expected fewer robots or fewer hop_steps");
  // Each robot merges each neighbour's table (N reports) every step; no more robots fit within comm_radius
  // than safety discs pack into it.
  const double rs = s.robots.safety_radius, reach = c.comm_radius / rs;
  const double merges = n * std::min(n, kDiscPacking * reach * reach + 1.0) * n;
  if (merges > kMaxKernelEvaluations)
    (given.comm_radius ? *given.comm_radius : at)
        .fail("decentralized: " + std::to_string(s.robot_count()) + " robots merging the tables of their neighbours " +
              "within comm_radius = " + fmt(c.comm_radius) + " m take up to " + fmt(merges) +
              " report merges a step, more than the " + fmt(kMaxKernelEvaluations) +
              " a step may take: expected fewer robots or a smaller comm_radius");
}

}  // namespace tubeswarm::load
