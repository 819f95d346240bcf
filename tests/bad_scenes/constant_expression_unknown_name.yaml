tube:
  curve:
    - parametric: {x: "5*cos(s)", y: "3*sin(s)", s: [0, 2*pj]}
  radius: 1
robots:
  placement: []
