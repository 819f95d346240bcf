// The safety preflight: what a scene implies for the controller's guarantee before anything runs
// (docs/safety.md). `validate` prints it, and `run` before it starts.
#pragma once

#include <string>
#include <vector>

#include "engine/scene.hpp"

namespace tubeswarm {

struct Preflight {
  // A robot held by the paper's u3 at d_t = r_s, on either side of any cross-section: the smallest ratio of
  // its Euclidean distance to the walls to d_t, and where (l, its centre). Below 1 it touches the wall.
  double clearance_ratio = 1.0;
  double clearance_l = 0.0;
  Vec2 clearance_at = Vec2::Zero();
  bool clearance_upper = true;  // on the p_u side
  double narrowest_radius = 0.0;  // [m] the smallest r_c along the tube
  long mirrored_pairs = 0;        // robot pairs placed exactly symmetric about the curve (same l, opposite lambda)
  std::vector<std::string> warnings;
};

// Samples the tube every r_s / 4, or every L / 20000 where that is coarser (at most 20,000 cross-sections:
// bounded work), and checks the swarm's placement.
Preflight safety_preflight(const Scene& scene);

// The preflight as lines of text, each starting with two spaces.
std::string describe(const Preflight& p, const Scene& scene);

// What `tubeswarm validate` says of a valid scene: its tube, narrow sections, robots, controller, simulation
// and the preflight.
std::string describe_scene(const Scene& s);

}  // namespace tubeswarm
