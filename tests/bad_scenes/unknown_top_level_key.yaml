robot:
  safety_radius: 0.5
