// A test plugin without the entry point: a shared library, but not a controller.
extern "C" int tubeswarm_not_a_controller() { return 1; }
