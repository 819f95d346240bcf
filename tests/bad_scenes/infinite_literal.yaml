simulation: {dt: -.inf}
