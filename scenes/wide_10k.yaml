# 10,000 robots in a long, wide tube (60 m) that narrows twice to a single file (r = 0.9 m, a narrow
# cross-section: r_s < r_c <= 2 r_s). A benchmark scene for large swarms: `tubeswarm bench scenes/wide_10k.yaml`.
name: wide_10k
description: 10,000 robots, a 60 m wide tube with a bend and two narrow sections

tube:
  curve:
    - line: {from: [0, 0], to: [350, 0]}
    - spline: {points: [[350, 0], [450, 15], [550, 0]], slopes: [0, 0]}
    - line: {to: [700, 0]}
  radius:
    piecewise:
      - {at: {x: 350}, r: 30}
      - {at: {x: 450}, r: 0.9}
      - {at: {x: 550}, r: 30}
      - {at: {x: 580}, r: 30}
      - {at: {x: 630}, r: 0.9}
      - {at: {x: 680}, r: 30}

robots:
  safety_radius: 0.5
  avoidance_radius: 0.7
  placement:
    # 250 columns along x, 40 rows across: 325 m by 51 m, 1.3 m apart.
    - grid: {origin: [2, -25.35], rows: 40, columns: 250, spacing: 1.3}

controller:
  type: flow_adaptive
  h: 1             # [m] a bandwidth of about one robot spacing
  kde_cutoff: 8    # bandwidths; what is left out weighs at most exp(-32) = 1.3e-14 of the kernel mass

simulation:
  dt: 0.01
  duration: 60

output:
  every: 100       # a metrics row every second
