tube:
  curve:
    - spline: {points: [[0, 0], [10, 1], [5, 0]]}
  radius: 2
robots:
  placement: []
