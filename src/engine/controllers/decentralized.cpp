#include "engine/controllers/decentralized.hpp"

#include <algorithm>
#include <cmath>

#include "engine/consensus.hpp"
#include "engine/controller.hpp"
#include "engine/controllers/api_vectors.hpp"
#include "engine/density.hpp"

namespace tubeswarm {

namespace {

// The report lifetime in steps, at least one, and no more than any run has (a lifetime of 1e300 s is "forever").
int lifetime_steps(double lifetime, double dt) {
  return static_cast<int>(std::clamp(std::round(lifetime / dt), 1.0, 1e9));
}

class Decentralized final : public api::Controller {
 public:
  Decentralized(const Scene& scene, int threads)
      : tube_(scene.tube),
        c_(scene.controller),
        threads_(threads),
        consensus_(scene.robot_count(),
                   ConsensusParams{c_.comm_radius, c_.hop_steps, c_.message_loss,
                                   lifetime_steps(c_.report_lifetime, scene.simulation.dt),
                                   scene.simulation.seed}) {
    const int n = scene.robot_count();
    pos_.setZero(2, n);
    l_.assign(n, 0.0);
    rho_.assign(n, 0.0);
    grad_.setZero(2, n);
  }

  api::Needs needs() const override { return {.density = false, .estimates = true}; }

  void control(const api::StepInput& in, api::StepOutput& out) override {
    active_.clear();
    for (int k = 0; k < in.count; ++k) {
      const api::RobotInput& r = in.robots[k];
      active_.push_back(r.id);
      pos_.col(r.id) = to_vec2(r.p);
      l_[r.id] = r.l;
    }
    consensus_.exchange(in.step, pos_, active_, l_, [&](int a, int b) { out.link(out.sink, a, b); });

    // rho_hat_i from the sensed neighbours (and robot i itself), first normalised by the true N ...
    KernelNeighbours sensed;
    sensed.radius = c_.sensing_radius;
    sense_grid_.build(pos_, active_, 0.5 * sensed.radius);
    sensed.grid = &sense_grid_;
    kernel_density_at_robots(pos_, active_, c_.h, sensed, threads_, rho_, grad_, scratch_);
    const double n_true = static_cast<double>(active_.size());
    for (int k = 0; k < in.count; ++k) {
      const api::RobotInput& r = in.robots[k];
      const int i = r.id;
      // ... then by robot i's own count: rho_hat_i = (N / N_i) x the sum over what it senses.
      consensus_.believed_l(i, in.step, believed_);
      const double n_i = c_.known_n ? n_true : static_cast<double>(believed_.size());
      const double rescale = n_true / n_i;
      const double rho_i = rho_[i] * rescale;
      const Vec2 grad_i = grad_.col(i) * rescale;
      const OccupiedRegion region = occupied_region(tube_, believed_);  // R_O_i and A_i from the reports
      const CurveFrame frame{to_vec2(r.p), to_vec2(r.tangent), to_vec2(r.normal), r.curvature};
      const Vec2 grad_rho_d = desired_density(tube_, region, Curvilinear{r.l, r.lambda}, frame).grad;
      const Vec2 u123 = to_vec2(r.u_safe);
      const Vec2 u4 = u_density(c_, rho_i, grad_i, grad_rho_d, u123);
      out.u4[k] = to_api(u4);
      out.command[k] = to_api(saturate(u123 + u4, c_.v_max));  // v_i, eq. (controller), on local estimates
      out.estimate[k] = {region.l_b, region.l_f, rho_i, n_i};
    }
  }

 private:
  const Tube& tube_;
  ControllerParams c_;
  int threads_;
  ReportConsensus consensus_;
  Eigen::Matrix2Xd pos_;        // [m] every robot's last position (those that left keep theirs)
  std::vector<double> l_;       // [m] and l
  std::vector<int> active_;
  NeighborGrid sense_grid_;
  std::vector<double> rho_, scratch_, believed_;
  Eigen::Matrix2Xd grad_;
};

}  // namespace

std::unique_ptr<api::Controller> make_decentralized(const Scene& scene, int threads) {
  return std::make_unique<Decentralized>(scene, threads);
}

}  // namespace tubeswarm
