// A sweep spec: the scene, the fixed overrides, the grid and random points, repetitions and seed
// (docs/sweeps.md). Loaded like a scene: every error names the spec's file:line:col and the field, and
// each value the scene would refuse is refused here, before anything runs. Throws SceneError.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tubeswarm {

inline constexpr long kMaxSweepRuns = 100'000;  // points x repetitions a spec may ask for

// A scene field and one value of it, as the YAML text `--set PATH=VALUE` takes, with where the spec gave it.
struct SweepValue {
  std::string path;      // the field, e.g. controller.k4
  std::string value;     // its value as one line of YAML, e.g. 2 or [1, 2]
  std::string location;  // file:line:col of the value in the spec
};

// One swept field and the values it takes.
struct SweepAxis {
  std::string path;
  std::vector<SweepValue> values;
};

// A field sampled uniformly in [lo, hi] for the random points.
struct SweepRange {
  std::string path;
  double lo = 0.0, hi = 0.0;
  std::string location;
};

inline constexpr const char* kSeedPath = "simulation.seed";

struct SweepSpec {
  std::string file;                  // the spec, as named on the command line
  std::string text;                  // its YAML text, as read
  std::string scene;                 // the scene file: absolute, resolved against the spec's folder
  std::vector<SweepValue> set;       // fixed overrides of every run
  std::vector<SweepAxis> grid;       // cartesian product, first axis slowest
  long random_count = 0;             // extra points, sampled in `ranges`
  std::vector<SweepRange> ranges;
  long repetitions = 1;              // runs per point, each with its own seed
  std::uint64_t seed = 1;            // the seeds of every run derive from it
  double jitter = 0.0;               // [m] seeded offsets for placements without randomness (default 0.1 r_s)
  std::vector<int> unseeded_placements;  // robots.placement entries that simulation.seed does not move and
                                         // whose jitter the spec does not give
  bool seed_given = false;           // simulation.seed is set or swept: it wins over the derived seed
  bool seeds_vary = false;           // the grid sweeps simulation.seed over several values
  bool load_plugins = true;          // false (sweep --dry-run): scenes checked without loading plugin code
  std::vector<std::string> plugin_files;  // every controller.plugin the runs load, for the inputs digest

  long point_count() const;          // grid points (1 for an empty grid with no random points) + random
  // The swept fields: the grid's, then the random ranges'.
  std::vector<std::string> parameters() const;
};

// Reads and checks the spec at `path`, and checks each value against the scene (loaded with the fixed
// overrides and that value) so that a value the scene refuses is named at its place in the spec.
// `load_plugins` false checks a plugin scene without loading (running) its library.
SweepSpec load_sweep_spec(const std::string& path, bool load_plugins = true);
SweepSpec load_sweep_spec_text(const std::string& text, const std::string& file, bool load_plugins = true);

}  // namespace tubeswarm
