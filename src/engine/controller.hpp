// The controller terms of model.md section 5: line approaching u1, robot avoidance u2, tube keeping u3,
// distribution regulation u4, and the saturation that gives v_i (flow-adaptive) or w_i (baseline).
#pragma once

#include "engine/scene.hpp"
#include "tube/curve.hpp"
#include "tube/walls.hpp"

namespace tubeswarm {

// sat(u, v_max): u if |u| <= v_max, else v_max u / |u|.
Vec2 saturate(const Vec2& u, double v_max);

// u1 = k1 t_c(l_i) (Remark 1's practical form).
Vec2 u_line(const ControllerParams& c, const CurveFrame& frame);

// One robot's share of u2 = -k2 sum_j V_m'(d) (p_i - p_j) / d, for a neighbour at offset p_i - p_j.
Vec2 u_avoid_pair(const ControllerParams& c, const RobotParams& r, const Vec2& offset, double d);

// u3 = -k3 V_t'(d_t) grad d_t, d_t the distance along C(l_i) to the wall on the robot's side.
Vec2 u_keep(const ControllerParams& c, const RobotParams& r, const Tube& tube, const CurveFrame& frame,
            const Curvilinear& q);

// u3 on the Euclidean distance to the walls: -k3 V_t'(d_w) grad d_w summed over p_u and p_d, each within
// r_a, with grad d_w the unit vector from the nearest wall point to p. Beyond a wall curve (d_t <= 0 on
// the robot's side) the section form takes over, which points back inside.
Vec2 u_keep_euclidean(const ControllerParams& c, const RobotParams& r, const Tube& tube, const Walls& walls,
                      const CurveFrame& frame, const Curvilinear& q, const Vec2& p);

// The factor c in [0, 1] that scales u4 so that |c u4| <= |u123| (condition (1)); with the capped
// scaling, so that |c u4| <= u4_cap |u123|.
double u_density_scale(U4Scaling scaling, double u4_cap, double u123_norm, double u4_norm);

// u4 = -alpha (grad rho_hat - grad rho_d) / rho_hat, scaled by u_density_scale against u123.
Vec2 u_density(const ControllerParams& c, double rho_hat, const Vec2& grad_rho_hat,
               const Vec2& grad_rho_d, const Vec2& u123);

}  // namespace tubeswarm
