tube:
  curve:
    - line: {from: [0, 0], length: 20, heading: 1e308}
  radius: 2
robots:
  placement:
    - positions: [[2, 0]]
