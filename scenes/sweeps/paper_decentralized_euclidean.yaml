# paper_decentralized.yaml under tubeswarm's default tube keeping, the Euclidean wall barrier (docs/safety.md:
# the paper's section barrier lets robots touch the steep walls of the necks), radii 2 h, 4 h and 8 h, loss
# 0 and 0.5: the safety check of docs/decentralized.md. The centralized reference is the point
# controller.type: flow_adaptive of paper_decentralized_reference.yaml with the same override.
scene: ../paper_narrow.yaml
set: {controller.type: decentralized, controller.hop_steps: 1, controller.tube_keeping: euclidean}
grid:
  controller.sensing_radius: [4, 8, 16]
  controller.comm_radius: [4, 8, 16]
  controller.message_loss: [0, 0.5]
repetitions: 5
seed: 1
