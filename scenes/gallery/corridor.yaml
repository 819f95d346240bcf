# A building floor's corridor: right-angle corners, each rounded by its own radius, and a narrow middle
# where a door leaves room for one robot at a time.
name: corridor
description: a zigzag corridor of four right-angle corners (radii 4, 3, 3 and 4 m), 3.6 m wide, 1.6 m at its middle
tube:
  curve:
    - polyline: {points: [[0, 0], [20, 0], [20, 16], [4, 16], [4, 32], [20, 32]], corner_radius: [4, 3, 3, 4]}
  radius:
    pieces:
      - {constant: 1.8, to: 36}
      - {cosine: 0.8, to: 39}
      - {constant: 0.8, to: 43}
      - {cosine: 1.8, to: 46}
      - {constant: 1.8}
robots:
  placement:
    - grid: {centre: {on_curve: 5}, rows: 3, columns: 4, spacing: 1.1}
      jitter: 0.03
simulation: {duration: 60}
