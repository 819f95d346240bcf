// The paper's baseline with a softer saturation: w_i = v_limit tanh(|u123| / v_limit) u123 / |u123|, which
// slows a robot down smoothly as u123 grows instead of cutting it at v_max. A plugin controller for
// tubeswarm: it reads the tool's safe-navigation term u123 (so it keeps the barriers u2 and u3) and
// returns each robot's velocity. Parameters (controller.params): v_limit [m/s], at most v_max, default v_max.
#include <cmath>
#include <cstdio>
#include <string_view>

#include "engine/controller_api.hpp"

namespace {

using tubeswarm::api::Vector;

class SoftSaturation final : public tubeswarm::api::Controller {
 public:
  explicit SoftSaturation(double v_limit) : v_limit_(v_limit) {}

  tubeswarm::api::Needs needs() const override { return {}; }  // no density, no estimates

  void control(const tubeswarm::api::StepInput& in, tubeswarm::api::StepOutput& out) override {
    for (int k = 0; k < in.count; ++k) {
      const Vector u = in.robots[k].u_safe;
      const double norm = std::hypot(u.x, u.y);
      if (norm == 0.0) {
        out.command[k] = {0.0, 0.0};
        continue;
      }
      const double speed = v_limit_ * std::tanh(norm / v_limit_);  // below both |u123| and v_limit
      out.command[k] = {speed * u.x / norm, speed * u.y / norm};
    }
  }

 private:
  double v_limit_;
};

tubeswarm::api::Controller* create(const tubeswarm::api::ControllerConfig& config, char* error, std::size_t size) {
  const double v_limit = config.param("v_limit", config.v_max);
  if (!(v_limit > 0.0) || v_limit > config.v_max) {
    std::snprintf(error, size, "controller.params.v_limit must be in (0, v_max = %g] m/s, got %g", config.v_max,
                  v_limit);
    return nullptr;
  }
  for (int k = 0; k < config.param_count; ++k)
    if (std::string_view(config.param_names[k]) != "v_limit") {
      std::snprintf(error, size, "unknown parameter controller.params.%s (this controller reads v_limit only)",
                    config.param_names[k]);
      return nullptr;
    }
  return new SoftSaturation(v_limit);
}

void destroy(tubeswarm::api::Controller* controller) { delete controller; }

const tubeswarm::api::ControllerPlugin kPlugin{tubeswarm::api::kControllerApiVersion, "soft_saturation", create,
                                               destroy};

}  // namespace

extern "C" __attribute__((visibility("default"))) const tubeswarm::api::ControllerPlugin* tubeswarm_controller_plugin() {
  return &kPlugin;
}
