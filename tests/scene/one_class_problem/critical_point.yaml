# r_c = pi^2 D + V^2 / 4D at K_c = 2, speed U.
scene: critical_point
problem: drift_channel
state: {r: 12}
material: {D: 0.8, V: 2, U: 0.5}
critical: {solve_for: r, K: 1.9, symmetry: S}
discretization: {N: 24}
