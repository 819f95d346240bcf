tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 2
robots:
  body_radius: 0.9
  placement:
    - positions: [[2, 0], [3.2, 0]]
