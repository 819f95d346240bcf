#include "engine/scene.hpp"

#include <cmath>

namespace tubeswarm {

double InflowParams::rate_at(double t) const {
  if (!arrivals_on || t < 0.0 || t > until) return 0.0;
  double rate = 0.0;
  for (const auto& [from, r] : schedule)
    if (t >= from) rate = r;
  return rate;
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
