# The paper's tube under a steady inflow (scenes/traffic/paper_inflow.yaml), the arrival rate from well
# below the tube's capacity to well above it, for the distribution gain k4 = 0 (u4 = 0: the paper's
# baseline w_i), 2, 4 (the paper's alpha) and 8; Poisson arrivals so that repetitions differ (docs/traffic.md).
# Flux, density and speed per section: /usr/bin/python3 tools/traffic_plots.py OUT
scene: ../traffic/paper_inflow.yaml
grid:
  controller.k4: [0, 2, 4, 8]
  robots.inflow.rate: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0]
set: {robots.inflow.arrivals: poisson}
repetitions: 5
seed: 1
