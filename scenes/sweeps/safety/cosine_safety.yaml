# The safety filter against the controller's own barriers on ../../cosine_neck.yaml: filter on or off, the paper's
# section barrier or the Euclidean one, under both controllers, 20 jittered repetitions a point
# (docs/safety.md's table; tools/safety_table.sh runs it).
scene: ../../cosine_neck.yaml
grid:
  safety.filter: [barrier_certificate, none]
  controller.tube_keeping: [section, euclidean]
  controller.type: [flow_adaptive, baseline]
repetitions: 20
seed: 1
