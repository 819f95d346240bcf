# The centralized flow_adaptive controller on the paper's main scenario, 20 jittered repetitions: the
# reference of paper_decentralized.yaml (docs/decentralized.md).
scene: ../paper_narrow.yaml
grid:
  controller.type: [flow_adaptive]
repetitions: 20
seed: 1
