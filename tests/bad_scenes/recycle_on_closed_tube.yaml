tube:
  closed: true
  curve:
    - parametric: {x: "10*cos(s)", y: "10*sin(s)", s: [0, 2*pi], segments: 256}
  radius: 2
robots:
  placement:
    - positions: [[10, 0]]
  recycle: true
