// Traffic through chosen cross-sections C(l_k) (output.sections; docs/traffic.md): the net number of
// robots crossing each (forward minus backward), and the density and speed of the robots near it. What
// the counts keep is State::Sections (state.hpp), what a row holds SectionMeasure (metrics.hpp).
#pragma once

#include <vector>

#include "engine/metrics.hpp"

namespace tubeswarm {

struct Scene;
struct State;



// Net crossings of [c, c + period) periodic copies of `section` by a robot moving from l = a to b.
long crossings_between(double a, double b, double section, double period);

// The stage after Box2D's step, on the new coordinates and before exits: each robot in the tube that
// passed a section counts there (one that reaches C(L) passes every section before it).
void count_crossings(const Scene& scene, State& state);
// The measures of every section now (metrics rows).
std::vector<SectionMeasure> measure_sections(const Scene& scene, State& state);

}  // namespace tubeswarm
