// A test plugin: the baseline's w_i = sat(u123, v_max) written against controller_api.hpp alone, so that a
// run through the plugin seam can be compared bit for bit with the built-in baseline.
#include <cmath>

#include "engine/controller_api.hpp"

namespace {

using namespace tubeswarm::api;

class CopyBaseline final : public Controller {
 public:
  explicit CopyBaseline(double v_max) : v_max_(v_max) {}
  Needs needs() const override { return {}; }
  void control(const StepInput& in, StepOutput& out) override {
    for (int k = 0; k < in.count; ++k) {
      const Vector u = in.robots[k].u_safe;
      const double norm = std::sqrt(u.x * u.x + u.y * u.y);  // as Eigen's norm() computes it
      out.command[k] = norm <= v_max_ ? u : Vector{v_max_ * u.x / norm, v_max_ * u.y / norm};
    }
  }

 private:
  double v_max_;
};

Controller* create(const ControllerConfig& config, char*, std::size_t) { return new CopyBaseline(config.v_max); }
void destroy(Controller* c) { delete c; }
const ControllerPlugin kPlugin{kControllerApiVersion, "copy_baseline", create, destroy};

}  // namespace

extern "C" const ControllerPlugin* tubeswarm_controller_plugin() { return &kPlugin; }
