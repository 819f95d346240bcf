tube:
  curve:
    - line: {from: [0, 0], to: [20000, 0]}
  radius: 2
robots:
  placement: []
