controller: {k1: "2"}
