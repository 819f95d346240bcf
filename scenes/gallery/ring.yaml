# A closed elliptical ring whose width swells and narrows twice a lap (no exit: the swarm circulates).
name: ring
description: a closed ellipse of semi-axes 12 and 7 m, width 1.6 to 2.6 m by a cosine of l
tube:
  closed: true
  curve:
    - parametric: {x: "12*cos(s)", y: "7*sin(s)", s: [0, 2*pi], segments: 512}
  radius: {expression: "1.3 + 0.5*cos(4*pi*l/L)"}
robots:
  placement:
    - random: {count: 16}
simulation: {duration: 30}
