tube:
  curve:
    - polyline: {points: [[0, 0], [20, 0], [20, 16], [4, 16]], corner_radius: [4, 14]}
  radius: 1.5
robots:
  placement: []
