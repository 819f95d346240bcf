#include "engine/controllers/baseline.hpp"

#include "base/parallel.hpp"
#include "engine/controller.hpp"
#include "engine/controllers/api_vectors.hpp"

namespace tubeswarm {

namespace {

class Baseline final : public api::Controller {
 public:
  Baseline(double v_max, int threads) : v_max_(v_max), threads_(threads) {}
  api::Needs needs() const override { return {}; }  // w_i reads no density

  void control(const api::StepInput& in, api::StepOutput& out) override {
    parallel_for(threads_, static_cast<size_t>(in.count),
                 [&](size_t k) { out.command[k] = to_api(saturate(to_vec2(in.robots[k].u_safe), v_max_)); });
  }

 private:
  double v_max_;
  int threads_;
};

}  // namespace

std::unique_ptr<api::Controller> make_baseline(const ControllerParams& params, int threads) {
  return std::make_unique<Baseline>(params.v_max, threads);
}

}  // namespace tubeswarm
