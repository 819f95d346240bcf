# A scene whose controller is a Python function (controllers/line_follower.py): runs from Python only.
name: python_line_follower
tube:
  curve:
    - line: {from: [0, 0], length: 12, heading: 0}
  radius: 1.5
robots:
  safety_radius: 0.2
  placement:
    - grid: {origin: [1, -0.6], rows: 3, columns: 3, spacing: 0.6}
controller:
  type: python
  module: ../controllers/line_follower.py
  function: follow
  params: {speed: 0.5}
  k1: 0.6
  v_max: 1.0
simulation:
  dt: 0.02
  duration: 2
