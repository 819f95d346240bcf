simulation: {duration: -30}
