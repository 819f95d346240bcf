tube:
  curve:
    - line: {from: [0, 0], to: [0, 0]}
  radius: 2
robots:
  placement: [{positions: [[0, 0]]}]
