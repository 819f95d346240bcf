tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius:
    pieces:
      - {cosine: 2, to: 10}
      - {constant: 2}
robots:
  placement: []
