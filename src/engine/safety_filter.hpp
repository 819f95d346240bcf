// The safety filter between any controller's command and the robot model (docs/safety.md, "The safety
// filter"): each robot's command replaced by the nearest velocity that keeps the discrete-time barrier
// conditions h(x_{k+1}) >= (1 - gamma) h(x_k) for every neighbour, h = d_ij - 2 r_s - delta, and every wall
// piece, h = d_w - r_s - delta (barrier certificates, Wang, Ames and Egerstedt 2017).
//
// Each condition is linearised at the step's positions. The distance to a point or to a segment is convex
// in p, so its linearisation bounds it from below: a velocity that meets the linear condition meets the
// true one after the step, exactly, not only to first order.
#pragma once

#include <span>
#include <vector>

#include "base/geometry.hpp"

namespace tubeswarm {

// normal . v >= bound, |normal| = 1.
struct HalfPlane {
  Vec2 normal = Vec2::Zero();
  double bound = 0.0;  // [m/s]
};

// The velocities a body can take in the step: |v - centre| <= radius.
struct ReachDisc {
  Vec2 centre = Vec2::Zero();  // [m/s]
  double radius = 0.0;         // [m/s]
};

struct FilteredCommand {
  Vec2 velocity = Vec2::Zero();  // [m/s]
  bool changed = false;          // the command broke a condition (or left the reach disc)
  bool feasible = true;          // no velocity met every condition: the relaxation rule chose it
  double relaxation = 0.0;       // [m/s] by how much every bound was lowered when infeasible (0 otherwise)
};

// The nearest velocity to `u` in the disc and every half-plane: the two-variable QP
// min |v - u|^2, solved exactly and deterministically by adding the constraints one at a time (the optimum
// of the first k, if it breaks constraint k + 1, lies on that constraint's line: a one-variable problem;
// RVO2's linearProgram2 solves its program the same way). u itself, bit for bit, when it meets them all.
// A bound beyond what the disc can give along its normal is first capped there (marked infeasible: that
// condition cannot be met this step); when no velocity then meets them all, every bound is lowered by the
// least common amount that leaves a feasible point (found by bisection), and the nearest velocity of that
// relaxed set is returned, marked infeasible. `changed` compares with the command brought into the disc.
FilteredCommand nearest_safe_velocity(const Vec2& u, const ReachDisc& reach, std::span<const HalfPlane> planes);

// The shares of the pair conditions: the robot ahead along the tube takes kShareAhead of the allowed
// approach, the one behind the rest (side by side, half each), so the robot ahead is not slowed by the one
// behind. Never 0: a robot's condition with a neighbour then binds only within the reach of barrier_reach().
inline constexpr double kShareAhead = 0.25;
// [m] the filter keeps clearances this far above the envelope: room for Box2D's single-precision positions.
inline constexpr double kFilterClearance = 1e-3;

// The share of robot i in the pair condition with j, from dl = l_i - l_j (wrapped on a loop).
double pair_share(double dl, double safety_radius);

// [rad] Symmetry breaking (the right-hand rule): a pair side by side along the tube (dl = 0) has its condition's
// normal turned by this angle, counter-clockwise for both robots, falling linearly to 0 at |dl| = 2 r_s. A
// mirror image turns the other way, so two robots mirrored about the curve get conditions that are not mirror
// images: at a neck one goes first, the other yields, with no random jitter.
inline constexpr double kYieldAngle = 0.05;
double yield_angle(double dl, double safety_radius);

// How far beyond its envelope a condition can bind at all: h < v_bound dt / (share gamma), times
// (1 + sin(kYieldAngle)) / cos(kYieldAngle) for the turned pair conditions. A neighbour or wall piece further
// than this cannot change the command, so the filter leaves it out.
double barrier_reach(double v_bound, double dt, double gamma, double share);

// The half-plane of robot i's condition with neighbour j: e . v_i >= b = -share gamma h / dt,
// e = (p_i - p_j) / d, h = d - 2 r_s - delta (h(x_{k+1}) >= (1 - gamma) h(x_k) when j keeps its share).
// Turned by `angle` (yield_angle): n = R(angle) e, n . v_i >= (b + v_bound sin(angle)) / cos(angle), which
// implies e . v_i >= b for every |v_i| <= v_bound, so the turn only ever adds margin.
// `margin` [m] is taken off h: for bodies that cannot stop at once (the double integrator) the distance their
// closing speed needs to brake, so that they slow earlier (a margin, not a guarantee: docs/safety.md); for
// positions seen late or with noise, how far the true ones may lie from them.
HalfPlane pair_condition(const Vec2& offset, double d, double safety_radius, double share, double gamma, double dt,
                         double angle = 0.0, double v_bound = 0.0, double margin = 0.0);

// The half-plane of a wall piece whose nearest point is `offset` = p - q away: g . v >= -gamma h / dt,
// g = offset / d, h = d - r_s - delta.
HalfPlane wall_condition(const Vec2& offset, double d, double safety_radius, double gamma, double dt,
                         double margin = 0.0);

// [m] how far a position the filter sees may lie from the true one: v_max dt for each step of latency, and
// kNoiseSigmas standard deviations of position noise in each of the two components.
inline constexpr double kNoiseSigmas = 4.0;
double seen_position_error(int latency_steps, double v_max, double dt, double position_noise);

// [m] the distance a closing speed needs to stop at `deceleration`: v^2 / (2 a) (0 when opening).
double braking_distance(double closing_speed, double deceleration);

}  // namespace tubeswarm
