tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 2
robots:
  placement:
    - grid: {origin: [1, 0], rows: 100000, columns: 10000, spacing: 1.1}
