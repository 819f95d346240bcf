// The smooth helper functions and barrier functions of the controller (model.md section 5).
#pragma once

namespace tubeswarm {

// Value and first derivative of a scalar function at one point.
struct Jet {
  double value;
  double slope;
};

// Cubic step sigma(x; d1, d2): 1 for x <= d1, 0 for x >= d2, C^1 with zero slope at both ends.
Jet cubic_step(double x, double d1, double d2);

// Saturation s(x; eps_s) on x >= 0: x, then an arc of radius eps_s, then 1 (C^1).
Jet smooth_saturation(double x, double eps_s);

// Robot avoidance barrier V_m(d) between two robots at distance d.
Jet avoidance_barrier(double d, double safety_radius, double avoidance_radius, double eps_m,
                      double eps_s);

// Tube keeping barrier V_t(d_t) for a robot at distance d_t from its wall along the cross-section.
Jet keeping_barrier(double d_t, double safety_radius, double avoidance_radius, double eps_t,
                    double eps_s);

}  // namespace tubeswarm
