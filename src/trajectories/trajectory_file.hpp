// trajectories.h5 (output.trajectories): every robot at every output step (its point, body, command, l,
// lambda, the controller's terms, densities and safety flags), the tube, and the contact and envelope
// tables, written through Debian's libhdf5 by an observer of the run loop (docs/outputs.md). It lives in libtubeswarm_trajectories.so,
// loaded only by runs that ask for it: HDF5 and the 35 libraries it links would cost every other
// command's start-up (docs/performance.md).
#pragma once

#include <memory>
#include <string>

#include "run/observer.hpp"

namespace tubeswarm {

// An observer writing `dir`/trajectories.h5 for the `take`-th take: as trajectories.h5.tmp.PID while the
// run goes, renamed into place when it ends (also after a stop or a fault, with its `completed` attribute
// false). Throws std::runtime_error naming the file if it cannot be written.
std::unique_ptr<RunObserver> open_trajectories(const Scene& scene, const std::string& dir, size_t take);

}  // namespace tubeswarm
