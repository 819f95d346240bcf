robots:
  safety_radius: 0.5
  avoidance_radius: 0.4
  placement: []
tube: {}
