tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 0.4
robots:
  placement: []
