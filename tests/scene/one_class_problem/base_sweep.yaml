# u = 1/4 - Y^2 for every drift: the forcing follows V.
scene: base_sweep
problem: drift_channel
sweep: {parameter: V, from: 1, to: 3, max_step: 1}
discretization: {N: 16}
