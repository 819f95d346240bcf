# The centralized flow_adaptive controller under the Euclidean wall barrier, 20 jittered repetitions: the
# reference of paper_decentralized_euclidean.yaml (docs/decentralized.md).
scene: ../paper_narrow.yaml
set: {controller.tube_keeping: euclidean}
grid:
  controller.type: [flow_adaptive]
repetitions: 20
seed: 1
