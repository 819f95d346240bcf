tube:
  curve:
    - line: {from: [0, 0], to: [10, 0]}
    - arc: {radius: 3, angle: 270}
    - line: {length: 8}
  radius: 1
robots:
  placement: [{positions: [[2, 0]]}]
