// Perturbations of the robots (robots.noise, latency_steps, dropout), seeded from simulation.seed and drawn
// in robot order on one thread: the same run on any number of threads, and on every platform.
//   - velocity noise: Gaussian, on each component of the velocity the body executes;
//   - position noise and latency: the controller sees each robot where it was latency_steps steps ago,
//     plus Gaussian noise; the physics, the metrics and the exits use the true positions;
//   - dropout: with its probability a robot keeps its last command for the step.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "base/geometry.hpp"
#include "tube/tube.hpp"

namespace tubeswarm {

struct RobotParams;

// Is any of the perturbations that change what the controller sees on?
bool perceives(const RobotParams& robots);

// The perturbations' own state, kept in State.
struct Perturbation {
  std::mt19937_64 rng;
  std::deque<Eigen::Matrix2Xd> history;  // the true positions of the last latency_steps + 1 steps, oldest first
  // What the controller sees, swapped into the state for its stages (simulation.cpp).
  Eigen::Matrix2Xd seen;
  std::vector<Curvilinear> seen_coord;
  std::vector<CurveFrame> seen_frame;
  Eigen::Matrix2Xd last_command;  // [m/s] each robot's command of the step before (dropout)

  // At t = 0: the seed, and the controller's view starting at the true one.
  void start(const RobotParams& robots, std::uint64_t seed, const Eigen::Matrix2Xd& pos,
             const std::vector<Curvilinear>& coord, const std::vector<CurveFrame>& frame);
  // `seen` for this step from the true positions `pos` of the robots in the tube.
  void sense(const RobotParams& robots, const Eigen::Matrix2Xd& pos, const std::vector<int>& active);
  // Robot i enters the world at p (robots.inflow): what the controller saw of its id before is forgotten.
  void enter(const RobotParams& robots, int i, const Vec2& p);
  // A pair of independent standard normal numbers (Box-Muller on 53-bit uniforms).
  Vec2 gaussian();
  // True with probability p.
  bool chance(double p);
};

}  // namespace tubeswarm
