# Omega = r - (4 - K^2)^2 - D (n pi)^2 - V^2/4D - i U K, n = 1, 2, 3 in one class.
scene: dispersion
problem: drift_channel
state: {r: 12}
material: {D: 1, V: 2, U: 0.5}
dispersion: {K_min: 1, K_max: 3, n_K: 9}
discretization: {N: 24}
