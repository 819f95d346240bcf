// Box2D's profiling timer, silenced. Box2D 2.4 times every step and every island of it with
// gettimeofday (b2World::Step, b2World::Solve, b2Island::Solve: about six clock reads per robot per step,
// 27 ns each on these machines), to fill a b2Profile that tubeswarm never reads: on the paper's scenario
// that was a tenth of the whole run. Box2D has no switch for it and calls its timer through the PLT, so
// these definitions, loaded before libbox2d, are the ones its calls bind to (docs/performance.md).
// The stages' own times (bench) come from std::chrono in simulation.cpp, not from here.
#include <box2d/b2_timer.h>

b2Timer::b2Timer() = default;  // NOLINT: the members stay unread

void b2Timer::Reset() {}

float b2Timer::GetMilliseconds() const { return 0.0f; }
