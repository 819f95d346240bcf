#include "engine/sections.hpp"

#include <algorithm>
#include <cmath>

#include "engine/scene.hpp"
#include "engine/state.hpp"

namespace tubeswarm {

long crossings_between(double a, double b, double section, double period) {
  if (!std::isfinite(period)) return (a < section && section <= b) - (b < section && section <= a);
  // Copies section + k period in (a, b] forward, in (b, a] backward.
  auto below = [&](double x) { return static_cast<long>(std::floor((x - section) / period)); };
  return below(b) - below(a);
}

void count_crossings(const Scene& scene, State& state) {
  SectionCounts& c = state.section_counts;
  const std::vector<double>& sections = scene.output.sections;
  if (sections.empty()) return;  // nothing to count: last_l is read only here
  const bool loop = scene.tube.closed();
  const double L = scene.tube.length(), period = loop ? L : INFINITY;
  const double window = scene.output.exit_rate_window;
  for (int i : state.active) {
    double& last = c.last_l[static_cast<size_t>(i)];
    double now = state.coord[i].l;
    if (std::isfinite(last) && loop) now = last + std::remainder(now - last, L);  // the short way round
    if (std::isfinite(last))
      for (size_t k = 0; k < sections.size(); ++k)
        if (const long n = crossings_between(last, now, sections[k], period); n != 0) {
          c.crossings[k] += n;
          if (state.time >= scene.output.measure_from) c.measured[k] += n;
          c.recent[k].emplace_back(state.time, static_cast<int>(n));
        }
    last = loop ? std::fmod(std::fmod(now, L) + L, L) : now;
  }
  for (auto& recent : c.recent)
    while (!recent.empty() && recent.front().first <= state.time - window) recent.pop_front();
}

std::vector<SectionMeasure> measure_sections(const Scene& scene, State& state) {
  const std::vector<double>& sections = scene.output.sections;
  std::vector<SectionMeasure> out(sections.size());
  const double L = scene.tube.length(), half = 0.5 * scene.output.section_length;
  const double window = scene.output.exit_rate_window;
  const bool loop = scene.tube.closed();
  for (size_t k = 0; k < sections.size(); ++k) {
    SectionMeasure& m = out[k];
    long net = 0;
    for (const auto& [t, n] : state.section_counts.recent[k]) net += t > state.time - window ? n : 0;
    m.flux = static_cast<double>(net) / window;
    // The window [l - half, l + half], cut to [0, L] on an open tube: density is per metre of tube.
    const double from = loop ? sections[k] - half : std::max(0.0, sections[k] - half);
    const double to = loop ? sections[k] + half : std::min(L, sections[k] + half);
    double speed_sum = 0.0;
    for (int i : state.active) {
      const double l = state.coord[i].l;
      const double d = loop ? std::abs(std::remainder(l - sections[k], L)) : std::abs(l - sections[k]);
      if (d > half || (!loop && (l < from || l > to))) continue;
      ++m.count;
      speed_sum += state.vel.col(i).dot(Tube::grad_l(state.frame[i], state.coord[i].lambda));
    }
    m.density = to > from ? m.count / (to - from) : NAN;
    m.speed = m.count > 0 ? speed_sum / m.count : NAN;
  }
  return out;
}

}  // namespace tubeswarm
