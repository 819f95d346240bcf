// The trajectory writer as a module of its own, as the renderer is (render/renderer_module.hpp):
// libtubeswarm_trajectories.so beside the executable, loaded on first use.
#pragma once

#include <memory>
#include <string>

#include "run/observer.hpp"

namespace tubeswarm {

struct TrajectoryModule {
  std::unique_ptr<RunObserver> (*open)(const Scene& scene, const std::string& dir, size_t take);
};

inline constexpr const char* kTrajectoryLibrary = "libtubeswarm_trajectories.so";
inline constexpr const char* kTrajectoryEntry = "tubeswarm_trajectory_module";

// The module in `folder`, loaded on the first call; throws std::runtime_error naming the file and the
// dynamic loader's reason if it cannot be loaded. Defined by the executable (src/cli/load_module.cpp).
const TrajectoryModule& load_trajectories(const std::string& folder);

}  // namespace tubeswarm

extern "C" const tubeswarm::TrajectoryModule* tubeswarm_trajectory_module();
