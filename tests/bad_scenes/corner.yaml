tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
    - line: {to: [30, 5]}
  radius: 2
robots:
  placement: []
