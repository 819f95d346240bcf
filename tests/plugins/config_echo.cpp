// A test plugin whose create() answers with what it was given, chosen by controller.params.answer:
// 0 refuses the scene with every constant of its ControllerConfig in the reason (so a test reads what a
// plugin sees), 1 refuses with no reason, 2 throws a std::exception, 3 throws an int, 4 creates a
// controller that holds every robot still.
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "engine/controller_api.hpp"

namespace {

using namespace tubeswarm::api;

class Still final : public Controller {
 public:
  Needs needs() const override { return {}; }
  void control(const StepInput& in, StepOutput& out) override {
    for (int k = 0; k < in.count; ++k) out.command[k] = Vector{0.0, 0.0};
  }
};

Controller* create(const ControllerConfig& c, char* error, std::size_t size) {
  const int answer = static_cast<int>(c.param("answer", 0));
  if (answer == 1) return nullptr;
  if (answer == 2) throw std::runtime_error("config_echo: create was told to throw");
  if (answer == 3) throw 7;
  if (answer == 4) return new Still;
  std::snprintf(error, size,
                "k1=%.17g k2=%.17g k3=%.17g k4=%.17g h=%.17g v_max=%.17g eps_s=%.17g r_s=%.17g r_a=%.17g L=%.17g "
                "closed=%d dt=%.17g seed=%llu robots=%d params=%d",
                c.k1, c.k2, c.k3, c.k4, c.h, c.v_max, c.eps_s, c.safety_radius, c.avoidance_radius, c.tube_length,
                c.tube_closed ? 1 : 0, c.dt, c.seed, c.robot_count, c.param_count);
  return nullptr;
}
void destroy(Controller* c) { delete c; }
const ControllerPlugin kPlugin{kControllerApiVersion, "config_echo", create, destroy};

}  // namespace

extern "C" const ControllerPlugin* tubeswarm_controller_plugin() { return &kPlugin; }
