tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  upper: 2
  lower: {expression: "1.5 + 0.1*x"}
robots:
  placement: []
