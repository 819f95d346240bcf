# 100,000 robots in a wide tube (300 m) that narrows to a single file (r = 0.9 m) ahead of the swarm, then
# bends and narrows again. The front reaches the first narrow section after about 35 s. A benchmark scene:
# `tubeswarm bench scenes/wide_100k.yaml --steps 30`.
name: wide_100k
description: 100,000 robots, a 300 m wide tube with two narrow sections and a bend

tube:
  curve:
    - line: {from: [0, 0], to: [800, 0]}
    - spline: {points: [[800, 0], [900, 30], [1000, 0]], slopes: [0, 0]}
  radius:
    piecewise:
      - {at: {x: 660}, r: 150}
      - {at: {x: 720}, r: 0.9}
      - {at: {x: 800}, r: 40}
      - {at: {x: 850}, r: 40}
      - {at: {x: 900}, r: 0.9}
      - {at: {x: 1000}, r: 40}

robots:
  safety_radius: 0.5
  avoidance_radius: 0.7
  placement:
    # 500 columns along x, 200 rows across: 649 m by 259 m, 1.3 m apart.
    - grid: {origin: [2, -129.35], rows: 200, columns: 500, spacing: 1.3}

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
