// A test plugin built as if for another version of the seam: the loader must refuse it.
#include "engine/controller_api.hpp"

namespace {
using namespace tubeswarm::api;
Controller* create(const ControllerConfig&, char*, std::size_t) { return nullptr; }
void destroy(Controller*) {}
const ControllerPlugin kPlugin{kControllerApiVersion + 1, "wrong_version", create, destroy};
}  // namespace

extern "C" const ControllerPlugin* tubeswarm_controller_plugin() { return &kPlugin; }
