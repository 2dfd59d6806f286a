# The boundary r_c = pi^2 D + V^2 / 4D for two drifts.
scene: sensitivity
problem: drift_channel
neutral: {from: 0.8, to: 1.0, mu_min: 2, mu_max: 20, K_min: 0.5, K_max: 4, n_K: 12}
sensitivity: {V: [1, 3], near: 0.9, window: 0.05, steps: 0}
discretization: {N: 24}
