tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: {piecewise: [{at: 0, r: 2}, {at: {x: 80}, r: 1}]}
robots:
  placement: []
