# The paper's main scenario (scenes/paper_narrow.yaml) under the decentralized controller: sensing and
# communication radii from 2 h to 8 h (h = 2 m) and message loss 0, 0.2, 0.5, with one step per hop,
# 5 jittered repetitions each (docs/decentralized.md). paper_decentralized_reference.yaml is the centralized
# flow_adaptive controller on the same scene.
scene: ../paper_narrow.yaml
set: {controller.type: decentralized, controller.hop_steps: 1}
grid:
  controller.sensing_radius: [4, 8, 12, 16]
  controller.comm_radius: [4, 8, 12, 16]
  controller.message_loss: [0, 0.2, 0.5]
repetitions: 5
seed: 1
