#include "engine/swarm.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

#include "base/interrupt.hpp"
#include "base/uniform.hpp"

namespace tubeswarm {

namespace {

constexpr long kAttemptsPerRobot = 2000;     // random placement gives up after count * this
constexpr long kMaxMisses = 200'000;         // ... or after this many failed attempts in a row
constexpr double kPlacementMargin = 1e-3;    // [m] extra clearance from walls and neighbours

// Buckets of centres by cell of side `cell`, for overlap queries.
class CellIndex {
 public:
  explicit CellIndex(double cell) : cell_(cell) {}
  void add(const Vec2& p, int id) { cells_[key(cell(p.x()), cell(p.y()))].push_back({p, id}); }
  // First id within min_distance of p, if any.
  std::optional<int> near(const Vec2& p, double min_distance) const {
    const long cx = cell(p.x()), cy = cell(p.y());
    std::optional<int> found;
    for (long y = cy - 1; y <= cy + 1; ++y)
      for (long x = cx - 1; x <= cx + 1; ++x) {
        const auto it = cells_.find(key(x, y));
        if (it == cells_.end()) continue;
        for (const auto& [q, id] : it->second)
          if ((q - p).norm() < min_distance && (!found || id < *found)) found = id;
      }
    return found;
  }

 private:
  long cell(double v) const { return static_cast<long>(std::floor(v / cell_)); }
  static long long key(long x, long y) { return (static_cast<long long>(x) << 32) ^ (y & 0xffffffffLL); }
  double cell_;
  std::unordered_map<long long, std::vector<std::pair<Vec2, int>>> cells_;
};

}  // namespace

std::vector<Vec2> grid_positions(const GridBlock& block) {
  std::vector<Vec2> out;
  out.reserve(static_cast<size_t>(block.rows * block.columns));
  for (long c = 0; c < block.columns; ++c)
    for (long k = 0; k < block.rows; ++k)
      out.push_back(block.origin + Vec2(block.spacing.x() * c, block.spacing.y() * k));
  return out;
}

void jitter_positions(std::vector<Vec2>& positions, double max_offset, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (Vec2& p : positions) {
    Vec2 offset;
    do {  // uniform in the disc: rejection from its square
      // Two statements: the order in which a call's arguments are evaluated is the compiler's to choose.
      const double x = 2.0 * uniform(rng) - 1.0;
      const double y = 2.0 * uniform(rng) - 1.0;
      offset = Vec2(x, y);
    } while (offset.squaredNorm() > 1.0);
    p += max_offset * offset;
  }
}

std::vector<Vec2> random_positions(const Tube& tube, const Walls& walls, const RandomBlock& block,
                                   double safety_radius, const std::vector<Vec2>& existing,
                                   std::vector<double>* l_out) {
  const double min_distance = 2.0 * safety_radius + kPlacementMargin;
  CellIndex index(min_distance);
  for (size_t k = 0; k < existing.size(); ++k) index.add(existing[k], static_cast<int>(k));
  std::mt19937_64 rng(block.seed);
  std::vector<Vec2> out;
  const long attempts = block.count * kAttemptsPerRobot;
  long misses = 0;
  for (long a = 0; a < attempts && misses < kMaxMisses && static_cast<long>(out.size()) < block.count; ++a, ++misses) {
    if (a % 4096 == 0) poll_long_work("placing robots at random", static_cast<long>(out.size()), block.count);
    const double l = block.l_from + (block.l_to - block.l_from) * uniform(rng);
    const double ru = tube.r_u(l).value, rd = tube.r_d(l).value;
    const double lambda = -rd + (ru + rd) * uniform(rng);
    const double accept = uniform(rng);
    const CurveFrame f = tube.frame(l);
    // Rejection by the area element (1 - kappa lambda) makes the density uniform in area.
    const double bound = 1.0 + std::abs(f.curvature) * std::max(ru, rd);
    if (accept * bound > 1.0 - f.curvature * lambda) continue;
    const Vec2 p = f.point + lambda * f.normal;
    if (walls.distance(p) <= safety_radius + kPlacementMargin) continue;
    if (index.near(p, min_distance)) continue;
    index.add(p, static_cast<int>(existing.size() + out.size()));
    out.push_back(p);
    if (l_out) l_out->push_back(l);
    misses = -1;  // the loop's ++ makes it 0
  }
  return out;
}

void locate_swarm(const Tube& tube, const std::vector<Vec2>& positions, const std::vector<double>& hint,
                  const std::function<void(int, const TubeLocation&)>& visit) {
  double previous = NAN;
  for (size_t i = 0; i < positions.size(); ++i) {
    if (i % 4096 == 0) poll_long_work("locating the robots in the tube", static_cast<long>(i), static_cast<long>(positions.size()));
    const double guess = i < hint.size() && std::isfinite(hint[i]) ? hint[i] : previous;
    const TubeLocation loc = std::isfinite(guess) ? tube.locate(positions[i], guess) : tube.locate(positions[i]);
    previous = loc.q.l;
    visit(static_cast<int>(i), loc);
  }
}

const std::vector<TubeLocation>& located_swarm(const Scene& scene, std::vector<TubeLocation>& scratch) {
  if (scene.initial_locations.size() == scene.initial_positions.size()) return scene.initial_locations;
  scratch.resize(scene.initial_positions.size());
  locate_swarm(scene.tube, scene.initial_positions, scene.placement_l,
               [&](int i, const TubeLocation& loc) { scratch[static_cast<size_t>(i)] = loc; });
  return scratch;
}

std::optional<std::pair<int, int>> first_overlap(const std::vector<Vec2>& centres, double min_distance) {
  CellIndex index(min_distance);
  for (size_t j = 0; j < centres.size(); ++j) {
    if (const auto i = index.near(centres[j], min_distance)) return std::make_pair(*i, static_cast<int>(j));
    index.add(centres[j], static_cast<int>(j));
  }
  return std::nullopt;
}

}  // namespace tubeswarm
