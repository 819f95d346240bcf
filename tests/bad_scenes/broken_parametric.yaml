tube:
  curve:
    - parametric: {x: "2 * s +", y: "s", s: [0, 5]}
  radius: 2
robots:
  placement: []
