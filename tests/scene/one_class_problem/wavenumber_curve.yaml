# r(K) = (4 - K^2)^2 + pi^2 D + V^2/4D through its minimum at K = 2.
scene: wavenumber_curve
problem: drift_channel
state: {r: 11}
curve: {solve_for: r, K: 2, K_min: 1.6, K_max: 2.4, mu_max: 100, max_step: 0.1}
discretization: {N: 24}
