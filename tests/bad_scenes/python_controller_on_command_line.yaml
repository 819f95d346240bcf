tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 2
robots:
  placement:
    - grid: {origin: [2, -0.75], rows: 2, columns: 2, spacing: 1.5}
controller: {type: python}
