# The paper's main scenario (Fig. A0; main1.m / main2.m of the authors' code), as in model.md section 6:
# 25 robots pass two narrow cross-sections (x = 20 and x = 60, width 1.6 m) in 30 s.
name: paper_narrow
description: Zhang et al. 2025, main scenario; narrow sections at x = 20 and x = 60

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
  placement:
    # x = 2 + 1.55 c, y = gamma_y(2) - 2.025 + 1.35 k, c, k = 0..4
    - grid: {origin: {on_curve: {x: 2}, offset: [0, -2.025]}, rows: 5, columns: 5, spacing: [1.55, 1.35]}

controller:
  type: flow_adaptive    # or baseline (the paper's w_i)
  k1: 2
  k2: 1
  k3: 1
  k4: 4                  # alpha
  h: 2                   # KDE bandwidth [m]
  eps_m: 1e-6
  eps_s: 1e-6
  eps_t: 1e-6
  v_max: 3               # [m/s]
  u4_scaling: capped     # |u4| <= u4_cap |u123|, the default; or exact (condition (1) at its edge) or steps (the reference's scan)
  u4_cap: 0.7            # c_max, the default (docs/safety.md); used by the capped scaling only
  kde_cutoff: exact      # the KDE sums over all robots, as the paper does

simulation:
  dt: 0.01               # [s]
  duration: 30           # [s]
  seed: 1

output:
  every: 10              # a metrics row every 0.1 s
  amd_window_start: 5    # [s] amd_mean averages AMD over t >= 5 s
