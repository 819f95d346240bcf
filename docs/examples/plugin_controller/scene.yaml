# The paper's main scenario under the plugin of this folder (README.md): its controller block is the only
# difference from scenes/paper_narrow.yaml. The plugin's path is relative to this file.
name: paper_narrow_soft_saturation
description: the paper's main scenario under the soft-saturation baseline plugin

tube:
  curve:
    - spline: {points: [[0, 0], [10, 1], [20, -1], [30, 0]], slopes: [0, 0]}
    - line: {to: [50, 0]}
    - spline: {points: [[50, 0], [60, 1], [70, 0]], slopes: [0, 0]}
  radius:
    piecewise:
      - {at: {x: 0}, r: 5}
      - {at: {x: 10}, r: 5}
      - {at: {x: 20}, r: 0.8}
      - {at: {x: 30}, r: 5}
      - {at: {x: 50}, r: 5}
      - {at: {x: 60}, r: 0.8}
      - {at: {x: 70}, r: 5}

robots:
  safety_radius: 0.5
  avoidance_radius: 0.7
  placement:
    - grid: {origin: {on_curve: {x: 2}, offset: [0, -2.025]}, rows: 5, columns: 5, spacing: [1.55, 1.35]}

controller:
  type: plugin
  plugin: ../../../build/plugin_controller/libsoft_saturation.so
  params: {v_limit: 2.5}
  k1: 2
  k2: 1
  k3: 1
  v_max: 3
  tube_keeping: section

simulation:
  dt: 0.01
  duration: 30
  seed: 1
