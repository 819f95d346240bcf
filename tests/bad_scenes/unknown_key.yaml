controller:
  kl: 2
