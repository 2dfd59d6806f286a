# r_c = D pi^2 at K_c = 2, speed U.
scene: critical_point
problem: swift_hohenberg_channel
state: {r: 8}
material: {D: 0.8, U: 0.5}
critical: {solve_for: r, K: 1.9, symmetry: S}
discretization: {N: 24}
