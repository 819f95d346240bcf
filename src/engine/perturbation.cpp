#include "engine/perturbation.hpp"

#include <cmath>
#include <numbers>

#include "base/uniform.hpp"
#include "engine/scene.hpp"

namespace tubeswarm {

namespace {

constexpr std::uint64_t kPerturbationStream = 0x9e3779b97f4a7c15ULL;  // keeps its draws apart from the placements'

}  // namespace

bool perceives(const RobotParams& r) { return r.position_noise > 0.0 || r.latency_steps > 0; }

void Perturbation::start(const RobotParams& r, std::uint64_t seed, const Eigen::Matrix2Xd& pos,
                         const std::vector<Curvilinear>& coord, const std::vector<CurveFrame>& frame) {
  rng.seed(seed ^ kPerturbationStream);
  history.clear();
  if (perceives(r)) {  // only what the scene's perturbations use: a plain run keeps no copies
    seen = pos;
    seen_coord = coord;
    seen_frame = frame;
  }
  if (r.dropout > 0.0) last_command.setZero(2, pos.cols());
}

void Perturbation::sense(const RobotParams& r, const Eigen::Matrix2Xd& pos, const std::vector<int>& active) {
  history.push_back(pos);
  while (history.size() > static_cast<size_t>(r.latency_steps) + 1) history.pop_front();
  const Eigen::Matrix2Xd& then = history.front();  // latency_steps ago, or t = 0 before that
  for (int i : active) {
    seen.col(i) = then.col(i);
    if (r.position_noise > 0.0) seen.col(i) += r.position_noise * gaussian();
  }
}

void Perturbation::enter(const RobotParams& r, int i, const Vec2& p) {
  for (Eigen::Matrix2Xd& then : history) then.col(i) = p;  // seen late, it is seen where it entered
  if (perceives(r)) seen.col(i) = p;
  if (r.dropout > 0.0) last_command.col(i).setZero();
}

Vec2 Perturbation::gaussian() {
  const double u1 = 1.0 - uniform(rng), u2 = uniform(rng);  // u1 in (0, 1]: log(u1) is finite
  const double radius = std::sqrt(-2.0 * std::log(u1)), angle = 2.0 * std::numbers::pi * u2;
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

bool Perturbation::chance(double p) { return uniform(rng) < p; }

}  // namespace tubeswarm
