simulation: {velocity_iterations: 0}
