# The paper's ground-robot experiment (section "Realistic applications to ground mobile robots"): 10
# differential-drive GRITSbots on the Robotarium's 3.2 m x 2.0 m arena, in a narrow annular virtual tube,
# 150 s at the testbed's 0.033 s step, with the paper's gains (model.md section 6, robotarium.md).
name: robotarium_annular
description: Zhang et al. 2025, Robotarium experiment; 10 unicycles in an elliptical ring whose narrowest half-width is 2 r_s

tube:
  closed: true
  # An ellipse of semi-axes 1.15 m and 0.6 m round the arena's centre, run counter-clockwise from (1.15, 0).
  curve:
    - parametric: {x: "1.15 * cos(s)", y: "0.6 * sin(s)", s: [0, 6.283185307179586], segments: 256}
  # Half-width 0.15 m = 2 r_s at the ends of the long axis (l = 0 and L/2), 0.25 m at the ends of the short one.
  radius:
    expression: "0.2 - 0.05 * cos(4 * pi * l / L)"

arena:                     # the testbed's floor; its edges are Box2D walls
  from: [-1.6, -1.0]
  to: [1.6, 1.0]
  robotarium_checks: true  # count the Robotarium's own flags in summary.json

robots:
  safety_radius: 0.075     # r_s [m]
  avoidance_radius: 0.12   # r_a [m]
  body_radius: 0.055       # the GRITSbot's 0.11 m diameter
  model: unicycle          # GRITSbot wheels and limits by default; the controlled point 0.05 m ahead
  placement:
    # On the curve, a tenth of its parameter apart (0.3 to 0.7 m), from s = 0.24 on.
    - positions: [[1.1170, 0.1426], [0.7430, 0.4579], [0.0852, 0.5984], [-0.6052, 0.5102], [-1.0644, 0.2272],
                  [-1.1170, -0.1426], [-0.7430, -0.4579], [-0.0852, -0.5984], [0.6052, -0.5102], [1.0644, -0.2272]]

controller:
  type: flow_adaptive
  k1: 0.05
  k2: 1
  k3: 1
  h: 0.15
  eps_m: 1e-6
  eps_s: 1e-6
  eps_t: 1e-6
  v_max: 0.1

simulation:
  dt: 0.033
  duration: 150

output:
  every: 30                # a metrics row about every second
