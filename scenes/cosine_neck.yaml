# A straight tube 42 m long whose half-width follows a cosine from 8 m down to 0.8 m at l = 20 m, stays
# 0.8 m to l = 22 m and mirrors back; 25 robots in a 5 x 5 grid placed exactly symmetric about the curve.
# Under the former default u4_scaling: exact, u4 cancelled u123 in the neck and Box2D saw hundreds of
# contacts; the mirrored pairs deadlock the Euclidean barrier without the safety filter (docs/safety.md):
# this scene is the regression test of the safe and efficient default.
name: cosine_neck
description: straight tube with a cosine neck of half-width 0.8 m; symmetric 5 x 5 grid

tube:
  curve:
    - line: {from: [0, 0], to: [42, 0]}
  radius:
    expression: "l < 20 ? 4.4 + 3.6 * cos(pi * l / 20) : (l <= 22 ? 0.8 : 4.4 + 3.6 * cos(pi * (42 - l) / 20))"

robots:
  safety_radius: 0.5
  avoidance_radius: 0.7
  placement:
    - grid: {origin: [1, -2.7], rows: 5, columns: 5, spacing: 1.35}

simulation:
  duration: 30
