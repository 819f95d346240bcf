tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: {expression: "2 - l / 5"}
robots:
  placement: []
