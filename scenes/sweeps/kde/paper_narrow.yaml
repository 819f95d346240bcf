# The density methods on the paper's main scenario, 20 jittered repetitions each (docs/performance.md, the
# density method's ensembles): every pair in double precision (exact, the scene's own), the pairs within
# 8 bandwidths with std::exp (cutoff) and with exp as a polynomial within 4e-13 of it (fast).
scene: ../../paper_narrow.yaml
set: {controller.kde_cutoff: 8}
grid:
  controller.kde_method: [exact, cutoff, fast]
repetitions: 20
seed: 1
