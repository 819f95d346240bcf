scene: ../../scenes/paper_narrow.yaml
grid: {simulation.seed: [1, 2]}
repetitions: 4
