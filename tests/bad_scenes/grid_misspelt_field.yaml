tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 2
robots:
  placement:
    - grid: {orign: [2, 0], rows: 1, columns: 1, spacing: 1.2}
