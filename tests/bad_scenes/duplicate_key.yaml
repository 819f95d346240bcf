controller: {k1: 1, k1: 2}
