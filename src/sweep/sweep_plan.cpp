#include "sweep/sweep_plan.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>

#include "base/splitmix.hpp"

namespace tubeswarm {

namespace {

constexpr std::uint64_t kSeedMask = (1ull << 53) - 1;  // seeds the scene accepts
constexpr std::uint64_t kRandomPointsStream = 0x72616e646f6dull;  // "random": the random points' own stream

std::string padded(long value, long count, int min_width) {
  int width = 1;
  for (long c = count - 1; c >= 10; c /= 10) ++width;
  char text[32];
  std::snprintf(text, sizeof text, "%0*ld", std::min(20, std::max(width, min_width)), value);
  return text;
}

// The shortest text that reads back as the same double.
std::string shortest(double v) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  return std::string(text, end);
}

}  // namespace

std::uint64_t run_seed(std::uint64_t spec_seed, const SweepPoint& point, long repetition) {
  std::string key;
  for (const SweepValue& v : point.values) key += v.path + "=" + v.value + "\n";
  const std::uint64_t h = splitmix64(splitmix64(spec_seed) ^ fnv1a(key)) ^ static_cast<std::uint64_t>(repetition);
  return splitmix64(h) & kSeedMask;
}

SweepPlan plan_sweep(const SweepSpec& spec, const std::string& scene_text, const std::string& version) {
  SweepPlan plan;
  plan.spec_digest = digest(spec.text);
  plan.scene_digest = digest(scene_text);
  const long count = spec.point_count();

  // The grid, first axis slowest, as nested loops in the order the spec writes them.
  std::vector<std::vector<SweepValue>> points;
  if (!spec.grid.empty() || spec.random_count == 0) {
    points.emplace_back();
    for (const SweepAxis& axis : spec.grid) {
      std::vector<std::vector<SweepValue>> next;
      for (const auto& head : points)
        for (const SweepValue& v : axis.values) {
          next.push_back(head);
          next.back().push_back(v);
        }
      points = std::move(next);
    }
  }
  // Random points: uniform in each range, from the spec's seed and the point's number only. The grid's
  // fields keep the scene's values there, as the ranges' fields do at the grid points.
  for (long j = 0; j < spec.random_count; ++j) {
    std::vector<SweepValue> values;
    std::uint64_t state = splitmix64(splitmix64(spec.seed ^ kRandomPointsStream) + static_cast<std::uint64_t>(j));
    for (const SweepRange& r : spec.ranges) {
      state = splitmix64(state);
      const double u = static_cast<double>(state >> 11) * 0x1.0p-53;  // [0, 1)
      values.push_back({r.path, shortest(r.lo + u * (r.hi - r.lo)), r.location});
    }
    points.push_back(std::move(values));
  }

  for (size_t k = 0; k < points.size(); ++k) {
    SweepPoint p;
    p.index = static_cast<long>(k);
    p.id = "p" + padded(p.index, count, 3);
    p.values = std::move(points[k]);
    for (long r = 0; r < spec.repetitions; ++r) {
      SweepRun run;
      run.id = p.id + "-r" + padded(r, spec.repetitions, 2);
      run.point = p.index;
      run.repetition = r;
      run.seed = run_seed(spec.seed, p, r);
      const auto add = [&run](const SweepValue& v) {
        run.overrides.push_back(v.path + "=" + v.value);
        if (v.path == kSeedPath) run.seed = std::strtoull(v.value.c_str(), nullptr, 10);  // a given seed wins
      };
      for (const SweepValue& v : spec.set) add(v);
      for (const SweepValue& v : p.values) add(v);
      if (!spec.seed_given) run.overrides.push_back(std::string(kSeedPath) + "=" + std::to_string(run.seed));
      // A placement the seed does not move gets seeded jitter, else its repetitions (or its swept seeds)
      // would be one run.
      if ((spec.repetitions > 1 || spec.seeds_vary) && spec.jitter > 0.0)
        for (int block : spec.unseeded_placements)
          run.overrides.push_back("robots.placement." + std::to_string(block) + ".jitter=" + shortest(spec.jitter));
      // Each text with its length in front, so that no newline inside a value can make two lists one key.
      std::string key;
      const auto append = [&key](const std::string& text) { key += std::to_string(text.size()) + ":" + text; };
      append(version);
      append(plan.scene_digest);
      for (const std::string& o : run.overrides) append(o);
      run.inputs = digest(key);
      plan.runs.push_back(std::move(run));
    }
    plan.points.push_back(std::move(p));
  }
  return plan;
}

}  // namespace tubeswarm
