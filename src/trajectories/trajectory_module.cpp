#include "trajectories/trajectory_module.hpp"

#include "trajectories/trajectory_file.hpp"

extern "C" const tubeswarm::TrajectoryModule* tubeswarm_trajectory_module() {
  static const tubeswarm::TrajectoryModule module{&tubeswarm::open_trajectories};
  return &module;
}
