# An asymmetric tube: the upper wall closes in while the lower one stays, so the swarm squeezes to one side.
name: asymmetric
description: r_u narrows from 3 to 0.9 m and back, r_d stays 1.5 m
tube:
  curve:
    - line: {from: [0, 0], to: [40, 0]}
  upper:
    pieces:
      - {constant: 3, to: 10}
      - {cosine: 0.9, to: 18}
      - {constant: 0.9, to: 24}
      - {cosine: 3, to: 32}
      - {constant: 3}
  lower: 1.5
robots:
  placement:
    - grid: {centre: [4, 0.5], rows: 3, columns: 4, spacing: 1.2}
      jitter: 0.05
simulation: {duration: 40}
