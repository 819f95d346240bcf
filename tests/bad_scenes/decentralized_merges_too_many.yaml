tube:
  curve:
    - line: {from: [0, 0], to: [100, 0]}
  radius: 40
robots:
  placement:
    - grid: {origin: [2, -35], rows: 55, columns: 55, spacing: 1.2}
controller: {type: decentralized, hop_steps: 0, comm_radius: 100}
