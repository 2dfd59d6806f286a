# The boundary r_c = D pi^2 does not move with U (only the speed does).
scene: sensitivity
problem: swift_hohenberg_channel
neutral: {from: 0.8, to: 1.0, mu_min: 2, mu_max: 20, K_min: 0.5, K_max: 4, n_K: 12}
sensitivity: {U: [0.5, 2], near: 0.9, window: 0.05, steps: 0}
discretization: {N: 24}
