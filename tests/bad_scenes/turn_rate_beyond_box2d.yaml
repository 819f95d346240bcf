tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 2
robots:
  model: unicycle
  max_turn_rate: 400
  placement:
    - positions: [[2, 0], [4, 0]]
