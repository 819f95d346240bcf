tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
    - line: {from: [21, 0], to: [30, 0]}
  radius: 2
robots:
  placement: []
