# A small sweep for docs/python.md: the line-following gain k1 on the paper's scene, 3 jittered runs each.
scene: ../../scenes/paper_narrow.yaml
set: {simulation.duration: 40}
grid:
  controller.k1: [0.5, 1.0, 2.0]
repetitions: 3
seed: 1
