# Makespans on ../../cosine_neck.yaml: the run goes on until the tube is empty (at most 120 s), with the safety
# filter and without it, 20 jittered repetitions a point (docs/safety.md).
scene: ../../cosine_neck.yaml
set: {simulation.duration: 120, simulation.until: all_exited}
grid:
  safety.filter: [barrier_certificate, none]
repetitions: 20
seed: 1
