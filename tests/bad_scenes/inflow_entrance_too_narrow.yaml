tube:
  curve:
    - line: {from: [0, 0], to: [40, 0]}
  radius: {expression: "0.54 + 0.1*l"}
robots:
  inflow: {rate: 1, at: 0.1}
