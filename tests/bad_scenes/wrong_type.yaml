controller: {k1: fast}
