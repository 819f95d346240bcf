// A sweep's plan: its points (grid, then random) and runs (repetitions of each), each run's seed and the
// digest of everything that decides its results, so that a resumed sweep knows what it may keep.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/digest.hpp"
#include "sweep/sweep_spec.hpp"

namespace tubeswarm {

struct SweepPoint {
  long index = 0;
  std::string id;                  // p000, p001, ...
  std::vector<SweepValue> values;  // the swept fields it sets: the grid's, or the random ranges'
};

struct SweepRun {
  std::string id;                      // p000-r00, ...
  long point = 0, repetition = 0;
  std::uint64_t seed = 0;              // simulation.seed of this run
  std::vector<std::string> overrides;  // PATH=VALUE, in the order they apply: set, point, seed, jitter
  std::string inputs;                  // digest of tubeswarm's version, the scene's text and the overrides
};

struct SweepPlan {
  std::vector<SweepPoint> points;
  std::vector<SweepRun> runs;        // point-major: every repetition of p000, then of p001, ...
  std::string spec_digest, scene_digest;
};

// A run's seed: from the spec's seed, the point's values and the repetition only, so that it does not
// depend on the executor, the job count, the order or the point's place in the list. Below 2^53.
std::uint64_t run_seed(std::uint64_t spec_seed, const SweepPoint& point, long repetition);

// The plan of a loaded spec; `scene_text` is the scene file's text, `version` tubeswarm's.
SweepPlan plan_sweep(const SweepSpec& spec, const std::string& scene_text, const std::string& version);

}  // namespace tubeswarm
