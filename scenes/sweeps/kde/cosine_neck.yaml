# The density methods on the cosine neck, 20 jittered repetitions each (docs/performance.md, the density
# method's ensembles): exact, cutoff and fast, as in paper_narrow.yaml.
scene: ../../cosine_neck.yaml
set: {controller.kde_cutoff: 8}
grid:
  controller.kde_method: [exact, cutoff, fast]
repetitions: 20
seed: 1
