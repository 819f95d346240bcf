tube:
  curve:
    - arc: {from: [0, 0], heading: 0, radius: 1, angle: 90}
  radius: 1.5
robots:
  placement: [{positions: [[0.3, 0]]}]
