# The paper's tube (scenes/paper_narrow.yaml) fed at the entrance for 300 s (docs/traffic.md): robots arrive
# at `rate` robots/s on a spawn line at l = 0.55 m, wait in order when its slots are taken, and the flux,
# density and speed are measured at both narrow sections and in the wide middle after a 60 s warm-up.
name: paper_inflow
description: Zhang et al. 2025's tube under a steady inflow; flux at the necks and the exit

tube:
  # Generating curve over x in [0, 70], y as a function of x, arc-length parametrised by tubeswarm.
  curve:
    - spline: {points: [[0, 0], [10, 1], [20, -1], [30, 0]], slopes: [0, 0]}
    - line: {to: [50, 0]}
    - spline: {points: [[50, 0], [60, 1], [70, 0]], slopes: [0, 0]}
  # Symmetric widths r_u = r_d = r(l): 5 m, falling smoothly to 0.8 m at x = 20 and x = 60 and back.
  radius:
    piecewise:
      - {at: {x: 0}, r: 5}
      - {at: {x: 10}, r: 5}
      - {at: {x: 20}, r: 0.8}
      - {at: {x: 30}, r: 5}
      - {at: {x: 50}, r: 5}
      - {at: {x: 60}, r: 0.8}
      - {at: {x: 70}, r: 5}

robots:
  safety_radius: 0.5     # r_s [m]
  avoidance_radius: 0.7  # r_a [m]
  inflow:
    rate: 1.0            # [robots/s]; sweep it (scenes/sweeps/fundamental_diagram.yaml)
    arrivals: regular    # or poisson
    when_blocked: defer  # arrivals that find every slot taken wait, in order, and are counted

controller:
  type: flow_adaptive
  k4: 4                  # alpha
  h: 2                   # KDE bandwidth [m]

simulation:
  dt: 0.01               # [s]
  duration: 300          # [s]
  seed: 1

output:
  every: 10              # a metrics row every 0.1 s
  measure_from: 60       # [s] the flow figures leave out the warm-up
  sections: [{x: 20}, {x: 40}, {x: 60}]  # the first neck, the wide middle, the second neck
