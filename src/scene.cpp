#include "scene.hpp"

#include <cmath>

namespace tubeswarm {

long Scene::total_steps() const { return std::lround(simulation.duration / simulation.dt); }

const char* to_string(RobotModel model) {
  switch (model) {
    case RobotModel::SingleIntegrator: return "single_integrator";
    case RobotModel::Unicycle: return "unicycle";
    case RobotModel::DoubleIntegrator: return "double_integrator";
  }
  return "?";
}

const char* to_string(WheelSaturation saturation) { return saturation == WheelSaturation::Scale ? "scale" : "clip"; }

const char* to_string(ControllerType type) {
  switch (type) {
    case ControllerType::FlowAdaptive: return "flow_adaptive";
    case ControllerType::Baseline: return "baseline";
    case ControllerType::Decentralized: return "decentralized";
    case ControllerType::Plugin: return "plugin";
  }
  return "?";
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
