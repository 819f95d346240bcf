# 10,000 robots in a wide tube (140 m) that narrows to a single file (r = 0.9 m, a narrow cross-section:
# r_s < r_c <= 2 r_s) ahead of the swarm, then bends and narrows again. The front reaches the first narrow
# section after about 35 s. A benchmark scene for large swarms: `tubeswarm bench scenes/wide_10k.yaml`.
name: wide_10k
description: 10,000 robots, a 140 m wide tube with two narrow sections and a bend

tube:
  curve:
    - line: {from: [0, 0], to: [260, 0]}
    - spline: {points: [[260, 0], [330, 20], [400, 0]], slopes: [0, 0]}
  radius:
    piecewise:
      - {at: {x: 140}, r: 70}
      - {at: {x: 200}, r: 0.9}
      - {at: {x: 260}, r: 30}
      - {at: {x: 300}, r: 30}
      - {at: {x: 350}, r: 0.9}
      - {at: {x: 400}, r: 30}

robots:
  safety_radius: 0.5
  avoidance_radius: 0.7
  placement:
    # 100 columns along x, 100 rows across: 129 m square, 1.3 m apart.
    - grid: {origin: [2, -64.35], rows: 100, columns: 100, spacing: 1.3}

controller:
  type: flow_adaptive
  # The paper's section barrier (the default) lets robots touch the funnel's steep walls; the safety filter
  # (the default, docs/safety.md) keeps them off: --set safety.filter=none shows the difference.
  h: 1             # [m] a bandwidth of about one robot spacing
  kde_cutoff: 8    # bandwidths; what is left out weighs at most exp(-32) = 1.3e-14 of the kernel mass

simulation:
  dt: 0.01
  duration: 60

output:
  every: 100       # a metrics row every second
