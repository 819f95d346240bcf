controller: {k1: .nan}
