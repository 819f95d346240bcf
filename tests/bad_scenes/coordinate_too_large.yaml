tube:
  curve:
    - line: {from: [0, 0], to: [1e300, 0]}
  radius: 2
robots:
  placement: []
