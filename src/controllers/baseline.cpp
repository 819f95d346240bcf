#include "controllers/baseline.hpp"

#include "controller.hpp"
#include "controllers/api_vectors.hpp"

namespace tubeswarm {

namespace {

class Baseline final : public api::Controller {
 public:
  explicit Baseline(double v_max) : v_max_(v_max) {}
  api::Needs needs() const override { return {}; }  // w_i reads no density

  void control(const api::StepInput& in, api::StepOutput& out) override {
    for (int k = 0; k < in.count; ++k) out.command[k] = to_api(saturate(to_vec2(in.robots[k].u_safe), v_max_));
  }

 private:
  double v_max_;
};

}  // namespace

std::unique_ptr<api::Controller> make_baseline(const ControllerParams& params) {
  return std::make_unique<Baseline>(params.v_max);
}

}  // namespace tubeswarm
