tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 2
robots:
  placement:
    - positions: [[2, 0], [4, 0]]
      headings: [0, 1.57]
