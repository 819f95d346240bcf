tube:
  curve:
    - line: {from: [0, 0], to: [40, 0]}
  radius: 3
robots:
  placement:
    - positions: [[2, 0]]
output:
  sections: [{x: 55}]
