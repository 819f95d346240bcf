# The paper's main scenario (scenes/paper_narrow.yaml) with the distribution gain k4 (alpha) from 0 to 8,
# 20 repetitions each: the grid placement is jittered by up to 0.05 m (0.1 r_s) per robot and
# repetition, so the intervals show how much of each result is chance (docs/sweeps.md).
scene: ../paper_narrow.yaml
grid:
  controller.k4: [0, 1, 2, 3, 4, 5, 6, 7, 8]
repetitions: 20
seed: 1
