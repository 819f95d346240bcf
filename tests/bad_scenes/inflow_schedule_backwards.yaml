tube:
  curve:
    - line: {from: [0, 0], to: [40, 0]}
  radius: 3
robots:
  inflow:
    schedule: [[0, 1], [20, 2], [10, 0]]
