// A test plugin that misbehaves on purpose, chosen by controller.params.mode: 1 throws a std::exception
// at step 5, 2 throws an int there, 3 never returns from step 5, 4 commands 1000 x v_max every step, 5 behaves
// but, once it has stepped, makes the process exit with status 3 at its very end, after its outputs (a crash at
// exit, seen from outside; a process that only loads the scene, as validate does, is not touched, but a Slurm
// sweep without --runs-per-task steps the scene to time it).
// Loading it touches the file named by TUBESWARM_TEST_PLUGIN_MARKER (if set): a test sees whether the
// library was loaded, that is whether its code ran. Mode 3 touches TUBESWARM_TEST_PLUGIN_STUCK (if set) as it
// begins the step it never ends.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include <dlfcn.h>

#include "engine/controller_api.hpp"

namespace {

using namespace tubeswarm::api;

struct MarkOnLoad {
  MarkOnLoad() {
    if (const char* path = std::getenv("TUBESWARM_TEST_PLUGIN_MARKER"))
      if (FILE* f = std::fopen(path, "w")) std::fclose(f);
  }
} mark_on_load;

// Mode 5: this library's static objects are destroyed when the process exits, as it is kept loaded
// (RTLD_NODELETE: tubeswarm's dlclose after the run does not unload it); this one then ends the process.
bool fail_at_exit = false;
struct FailAtExit {
  ~FailAtExit() {
    if (fail_at_exit) std::_Exit(3);
  }
} fail_at_exit_hook;

void stay_loaded() {
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&stay_loaded), &self) != 0 && self.dli_fname != nullptr)
    dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}

class Hostile final : public Controller {
 public:
  Hostile(int mode, double v_max) : mode_(mode), v_max_(v_max) {}
  Needs needs() const override { return {}; }
  void control(const StepInput& in, StepOutput& out) override {
    if (mode_ == 5 && !fail_at_exit) {
      fail_at_exit = true;
      stay_loaded();
    }
    if (in.step >= 5 && mode_ == 1) throw std::runtime_error("hostile plugin: mode 1");
    if (in.step >= 5 && mode_ == 2) throw 42;
    volatile bool stuck = in.step >= 5 && mode_ == 3;  // volatile: the loop must not be optimised away
    if (stuck)  // the event a test waits on: the step that never returns has begun
      if (const char* path = std::getenv("TUBESWARM_TEST_PLUGIN_STUCK"))
        if (FILE* f = std::fopen(path, "w")) std::fclose(f);
    while (stuck) {
    }
    const double scale = mode_ == 4 ? 1000.0 : 1.0;
    for (int k = 0; k < in.count; ++k) {
      const Vector u = in.robots[k].u_safe;
      const double norm = std::sqrt(u.x * u.x + u.y * u.y);
      const double s = norm > 0.0 ? scale * v_max_ / norm : 0.0;
      out.command[k] = mode_ == 4 ? Vector{s * u.x, s * u.y} : (norm <= v_max_ ? u : Vector{v_max_ * u.x / norm, v_max_ * u.y / norm});
    }
  }

 private:
  int mode_;
  double v_max_;
};

Controller* create(const ControllerConfig& config, char* error, std::size_t size) {
  int mode = 0;
  for (int k = 0; k < config.param_count; ++k)
    if (std::string_view(config.param_names[k]) == "mode") mode = static_cast<int>(config.param_values[k]);
  if (mode < 0 || mode > 5) {
    std::snprintf(error, size, "controller.params.mode must be 0 to 5");
    return nullptr;
  }
  return new Hostile(mode, config.v_max);
}
void destroy(Controller* c) { delete c; }
const ControllerPlugin kPlugin{kControllerApiVersion, "hostile", create, destroy};

}  // namespace

extern "C" const ControllerPlugin* tubeswarm_controller_plugin() { return &kPlugin; }
