# r(K) = (4 - K^2)^2 + D pi^2 through its minimum at K = 2.
scene: wavenumber_curve
problem: swift_hohenberg_channel
state: {r: 10}
curve: {solve_for: r, K: 2, symmetry: S, K_min: 1.6, K_max: 2.4, mu_max: 100, max_step: 0.1}
discretization: {N: 24}
