# An S-bend: a left turn then a right one, at constant width.
name: s_bend
description: two 90 degree arcs of radius 8 m, turning left then right, 4 m wide
tube:
  curve:
    - line: {from: [0, 0], to: [10, 0]}
    - arc: {radius: 8, angle: 90}
    - arc: {radius: 8, angle: -90}
    - line: {length: 10}
  radius: 2
robots:
  placement:
    - grid: {centre: {on_curve: 4}, rows: 3, columns: 4, spacing: 1.2}
      jitter: 0.05
simulation: {duration: 30}
