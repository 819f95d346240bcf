# Throughput (docs/sweeps.md): 1,000 runs of the paper's scenario (scenes/paper_narrow.yaml, 30 s each), k4
# from 0 to 7.84 in 50 steps, 20 repetitions each: the sweep tools/sweep_throughput.sh times.
scene: ../paper_narrow.yaml
grid:
  controller.k4: [0, 0.16, 0.32, 0.48, 0.64, 0.8, 0.96, 1.12, 1.28, 1.44, 1.6, 1.76, 1.92, 2.08, 2.24, 2.4, 2.56, 2.72, 2.88, 3.04, 3.2, 3.36, 3.52, 3.68, 3.84, 4, 4.16, 4.32, 4.48, 4.64, 4.8, 4.96, 5.12, 5.28, 5.44, 5.6, 5.76, 5.92, 6.08, 6.24, 6.4, 6.56, 6.72, 6.88, 7.04, 7.2, 7.36, 7.52, 7.68, 7.84]
repetitions: 20
seed: 1
