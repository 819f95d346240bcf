# The density methods on 10,000 robots, 20 jittered repetitions each (docs/performance.md, the density
# method's ensembles): the pairs within 8 bandwidths with std::exp (cutoff, whose runs are the exact sum's:
# docs/performance.md, the cutoff table) and with exp as a polynomial within 4e-13 of it (fast). The exact
# sum over every pair would be 10^8 kernels a step. The first 20 s: the swarm's compression in the funnel
# (x = 140 to 200 m), where its contacts were; the front reaches the single file after about 35 s, so no
# robot exits.
scene: ../../wide_10k.yaml
set: {simulation.duration: 20}
grid:
  controller.kde_method: [cutoff, fast]
repetitions: 20
seed: 1
