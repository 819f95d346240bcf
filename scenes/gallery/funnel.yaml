# A funnel: a wide mouth narrowing to a single-file channel (r_c between r_s and 2 r_s), and out.
name: funnel
description: a 6 m wide mouth narrowing by a cosine to a 1.6 m single-file channel
tube:
  curve:
    - line: {from: [0, 0], to: [50, 0]}
  radius:
    pieces:
      - {constant: 3, to: 12}
      - {cosine: 0.8, to: 24}
      - {constant: 0.8, to: 42}
      - {smoothstep: 2}
robots:
  placement:
    - grid: {centre: [5, 0], rows: 4, columns: 5, spacing: 1.3}
      jitter: 0.05
simulation: {duration: 40}
