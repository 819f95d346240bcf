tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: {expression: "if(l < 10, 2, 3)"}
robots:
  placement: []
