# A V-shaped bend with 100 robots in four staggered blocks.
name: v_bend
description: a V of two 40 m legs meeting at 60 degrees with a rounded corner; 100 robots in four blocks
tube:
  curve:
    - polyline: {points: [[0, 0], [40, -23.09], [80, 0]], corner_radius: 12}
  radius: 4
robots:
  placement:
    - grid: {centre: {on_curve: 4}, rows: 5, columns: 5, spacing: 1.2}
    - grid: {centre: {on_curve: 11}, rows: 5, columns: 5, spacing: 1.2}
    - grid: {centre: {on_curve: 18}, rows: 5, columns: 5, spacing: 1.2}
    - grid: {centre: {on_curve: 25}, rows: 5, columns: 5, spacing: 1.2}
simulation: {duration: 60}
