tube:
  curve:
    - line: {from: [0, 0], to: [400, 0]}
  radius: 200
robots:
  placement:
    - grid: {origin: [2, -190], rows: 300, columns: 300, spacing: 1.2}
controller: {type: decentralized, comm_radius: 50}
