tube:
  curve:
    - spline: {form: parametric, points: [[0, 0], [5, 1], [5, 1], [10, 0]]}
  radius: 2
robots:
  placement: []
