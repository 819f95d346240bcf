# The safety filter's barrier rate (gamma = rate x dt a step, at most 1) on ../../cosine_neck.yaml under both
# controllers, 20 jittered repetitions a point: what the default is chosen by (docs/safety.md).
scene: ../../cosine_neck.yaml
grid:
  safety.barrier_rate: [10, 20, 50, 100]
  controller.type: [flow_adaptive, baseline]
repetitions: 20
seed: 1
