tube:
  curve:
    - line: {from: [0, 0], to: [40, 0]}
  radius: 3
robots:
  inflow: {rate: -2}
