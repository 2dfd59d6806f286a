# Omega = r - (4 - K^2)^2 - D pi^2 - i U K: dominant at K = 2, growth r - D pi^2, speed U.
scene: dispersion
problem: swift_hohenberg_channel
state: {r: 12}
material: {D: 1, U: 0.5}
dispersion: {K_min: 1, K_max: 3, n_K: 9}
discretization: {N: 24}
