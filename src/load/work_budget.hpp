// The work budget of a scene, checked before anything runs: the kernel evaluations a step may take (the
// KDE and the density error's quadrature) and the decentralized controller's report tables and merges.
// What is over budget is refused at the field that makes it so.
#pragma once

#include <optional>

#include "engine/scene.hpp"
#include "load/scene_values.hpp"

namespace tubeswarm::load {

inline constexpr double kMaxConsensusBytes = 2e9;  // the decentralized controller's report tables

// The kernel evaluations of a step with `robots` robots, at most kMaxKernelEvaluations; refused at
// `bandwidth` (h or kde_cutoff as given) if there is one, else at `at`.
void check_work_per_step(const Scene& s, double robots, const YamlValue& at, const std::optional<YamlValue>& bandwidth);
// The decentralized controller's memory and merges a step.
void check_controller(const Scene& s, const GivenFields& given);

}  // namespace tubeswarm::load
