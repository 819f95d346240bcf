# 100,000 robots in a long, wide tube (140 m) that narrows twice to a single file (r = 0.9 m, a narrow
# cross-section: r_s < r_c <= 2 r_s). A benchmark scene for large swarms: `tubeswarm bench scenes/wide_100k.yaml`.
name: wide_100k
description: 100,000 robots, a 140 m wide tube with a bend and two narrow sections

tube:
  curve:
    - line: {from: [0, 0], to: [1350, 0]}
    - spline: {points: [[1350, 0], [1500, 30], [1650, 0]], slopes: [0, 0]}
    - line: {to: [1900, 0]}
  radius:
    piecewise:
      - {at: {x: 1350}, r: 70}
      - {at: {x: 1500}, r: 0.9}
      - {at: {x: 1650}, r: 70}
      - {at: {x: 1700}, r: 70}
      - {at: {x: 1800}, r: 0.9}
      - {at: {x: 1880}, r: 70}

robots:
  safety_radius: 0.5
  avoidance_radius: 0.7
  placement:
    # 1000 columns along x, 100 rows across: 1300 m by 129 m, 1.3 m apart.
    - grid: {origin: [2, -64.35], rows: 100, columns: 1000, spacing: 1.3}

controller:
  type: flow_adaptive
  h: 1             # [m] a bandwidth of about one robot spacing
  kde_cutoff: 8    # bandwidths; what is left out weighs at most exp(-32) = 1.3e-14 of the kernel mass

simulation:
  dt: 0.01
  duration: 60

output:
  every: 100       # a metrics row every second
