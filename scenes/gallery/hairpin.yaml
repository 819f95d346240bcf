# A hairpin: out along a straight, round a half circle, and back beside the way in.
name: hairpin
description: two 20 m straights joined by a U-turn of radius 3 m, 3.2 m wide; the legs' walls 2.8 m apart
tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
    - arc: {radius: 3, angle: 180}
    - line: {length: 20}
  radius: 1.6
robots:
  placement:
    - grid: {centre: {on_curve: 5}, rows: 2, columns: 5, spacing: 1.2}
      jitter: 0.05
simulation: {duration: 40}
