#include "engine/scene.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace tubeswarm {

double InflowParams::rate_at(double t) const {
  if (!arrivals_on || t < 0.0 || t > until || schedule.empty()) return 0.0;
  // The last row starting at or before t (the rows' `from` increase).
  const auto row = std::upper_bound(schedule.begin(), schedule.end(), t,
                                    [](double time, const std::pair<double, double>& r) { return time < r.first; });
  return row == schedule.begin() ? 0.0 : std::prev(row)->second;
}

double InflowParams::rate_integral(double a, double b) const {
  if (!arrivals_on) return 0.0;
  a = std::max(a, 0.0);
  b = std::min(b, until);
  double sum = 0.0;
  for (auto row = std::upper_bound(schedule.begin(), schedule.end(), a,
                                   [](double time, const std::pair<double, double>& r) { return time < r.first; });
       a < b;) {
    const double rate = row == schedule.begin() ? 0.0 : std::prev(row)->second;
    const double end = row == schedule.end() ? b : std::min(b, row->first);
    sum += rate * (end - a);
    a = end;
    if (row != schedule.end()) ++row;
  }
  return sum;
}

long Scene::total_steps() const { return std::lround(simulation.duration / simulation.dt); }

const char* to_string(WheelSaturation saturation) { return saturation == WheelSaturation::Scale ? "scale" : "clip"; }

const char* to_string(ControllerType type) {
  for (const ControllerName& c : kControllerNames)
    if (c.type == type) return c.name;
  return "?";
}

std::vector<std::string> controller_names() {
  std::vector<std::string> names;
  for (const ControllerName& c : kControllerNames) names.emplace_back(c.name);
  return names;
}

std::optional<ControllerType> controller_type(const std::string& name) {
  for (const ControllerName& c : kControllerNames)
    if (name == c.name) return c.type;
  return std::nullopt;
}

const char* to_string(TubeKeeping keeping) { return keeping == TubeKeeping::Section ? "section" : "euclidean"; }

const char* to_string(SafetyFilter filter) {
  return filter == SafetyFilter::BarrierCertificate ? "barrier_certificate" : "none";
}

const char* to_string(KdeMethod method) {
  switch (method) {
    case KdeMethod::Exact: return "exact";
    case KdeMethod::Cutoff: return "cutoff";
    case KdeMethod::Fast: return "fast";
  }
  return "?";
}

const char* to_string(U4Scaling scaling) {
  switch (scaling) {
    case U4Scaling::Capped: return "capped";
    case U4Scaling::Exact: return "exact";
    case U4Scaling::Steps: return "steps";
  }
  return "?";
}

const char* to_string(DensityLayer layer) {
  switch (layer) {
    case DensityLayer::Density: return "density";
    case DensityLayer::Error: return "error";
    case DensityLayer::None: return "none";
  }
  return "?";
}

const char* to_string(CameraMode mode) { return mode == CameraMode::Fit ? "fit" : "follow"; }

}  // namespace tubeswarm
