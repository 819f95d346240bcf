# A long tube with three narrow sections, the paper's two and one more.
name: three_necks
description: 110 m, widths 4 m falling by smoothsteps to 0.8 m at x = 25, 55 and 85
tube:
  curve:
    - line: {from: [0, 0], to: [110, 0]}
  radius:
    piecewise:
      - {at: 15, r: 4}
      - {at: 25, r: 0.8}
      - {at: 35, r: 4}
      - {at: 45, r: 4}
      - {at: 55, r: 0.8}
      - {at: 65, r: 4}
      - {at: 75, r: 4}
      - {at: 85, r: 0.8}
      - {at: 95, r: 4}
robots:
  placement:
    - grid: {centre: [5, 0], rows: 5, columns: 5, spacing: [1.55, 1.35]}
      jitter: 0.05
simulation: {duration: 60}
