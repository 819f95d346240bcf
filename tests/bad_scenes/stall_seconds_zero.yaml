safety:
  stall_seconds: 0
tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 2
robots:
  placement:
    - grid: {origin: [2, 0], rows: 1, columns: 2, spacing: 1.5}
