tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius:
    pieces:
      - {constant: 2}
      - {cosine: 3}
robots:
  placement: []
