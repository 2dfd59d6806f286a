# The boundary r_c(D) = pi^2 D + V^2 / 4D (K = 2 throughout), traced along D.
scene: neutral_curve
problem: drift_channel
neutral: {from: 0.6, to: 1.0, mu_min: 2, mu_max: 20, K_min: 0.5, K_max: 4, n_K: 12}
discretization: {N: 24}
