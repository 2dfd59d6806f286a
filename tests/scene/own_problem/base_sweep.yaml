scene: base_sweep
problem: swift_hohenberg_channel
sweep: {parameter: r, from: 1, to: 5, max_step: 1}
discretization: {N: 16}
