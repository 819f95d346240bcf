// Initial placement of the swarm: grid blocks, explicit positions, or random non-overlapping placement
// in a stretch of the tube; and the checks of Assumption 3 (discs disjoint and inside the tube).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "engine/scene.hpp"
#include "tube/walls.hpp"

namespace tubeswarm {

struct GridBlock {
  Vec2 origin = Vec2::Zero();    // [m] centre of the robot in column 0, row 0
  long rows = 1, columns = 1;    // rows stack along y, columns along x
  Vec2 spacing = Vec2(1.0, 1.0); // [m] between columns (x) and rows (y)
};

struct RandomBlock {
  long count = 0;
  double l_from = 0.0, l_to = 0.0;  // [m] stretch of the tube to fill
  std::uint64_t seed = 1;
};

std::vector<Vec2> grid_positions(const GridBlock& block);

// Uniform in area over the stretch, each disc inside the tube and apart from `existing` and each other.
// Returns fewer than `count` positions when it cannot fit them in a bounded number of attempts.
// If `l_out` is given, each position's l is appended to it (the warm start of its projections).
std::vector<Vec2> random_positions(const Tube& tube, const Walls& walls, const RandomBlock& block,
                                   double safety_radius, const std::vector<Vec2>& existing,
                                   std::vector<double>* l_out = nullptr);

// Locates every robot at t = 0 in order: robot i's projection starts at hint[i] where it is finite (random
// placement knows each l) and at robot i - 1's l otherwise (blocks are laid robot after robot), so that no
// robot needs the global search, whose cost grows with the tube's length. Calls visit(i, location); polls
// for a stop signal.
void locate_swarm(const Tube& tube, const std::vector<Vec2>& positions, const std::vector<double>& hint,
                  const std::function<void(int, const TubeLocation&)>& visit);

// Every robot's location at t = 0: the scene's initial_locations, located once by the loader; or, for a
// scene built by hand, located now (locate_swarm) into `scratch`.
const std::vector<TubeLocation>& located_swarm(const Scene& scene, std::vector<TubeLocation>& scratch);

// Moves each position by its own uniform offset in the disc of radius `max_offset` [m], drawn from `seed`:
// the same offsets for the same seed on every platform, so that seeds matter for grid and listed placements
// and knife-edge symmetry can be broken on purpose.
void jitter_positions(std::vector<Vec2>& positions, double max_offset, std::uint64_t seed);

// The first pair (i < j) of centres closer than min_distance.
std::optional<std::pair<int, int>> first_overlap(const std::vector<Vec2>& centres, double min_distance);

}  // namespace tubeswarm
