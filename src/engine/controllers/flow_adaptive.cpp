#include "engine/controllers/flow_adaptive.hpp"

#include "base/parallel.hpp"
#include "engine/controller.hpp"
#include "engine/controllers/api_vectors.hpp"

namespace tubeswarm {

namespace {

class FlowAdaptive final : public api::Controller {
 public:
  FlowAdaptive(const ControllerParams& c, int threads) : c_(c), threads_(threads) {}
  api::Needs needs() const override { return {.density = true}; }

  void control(const api::StepInput& in, api::StepOutput& out) override {
    parallel_for(threads_, static_cast<size_t>(in.count), [&](size_t k) {
      const api::RobotInput& r = in.robots[k];
      const Vec2 u123 = to_vec2(r.u_safe);
      const Vec2 u4 = u_density(c_, r.rho_hat, to_vec2(r.grad_rho_hat), to_vec2(r.grad_rho_d), u123);
      out.u4[k] = to_api(u4);
      out.command[k] = to_api(saturate(u123 + u4, c_.v_max));  // v_i, eq. (controller)
    });
  }

 private:
  ControllerParams c_;
  int threads_;
};

}  // namespace

std::unique_ptr<api::Controller> make_flow_adaptive(const ControllerParams& params, int threads) {
  return std::make_unique<FlowAdaptive>(params, threads);
}

}  // namespace tubeswarm
