simulation: {dt: 5}
