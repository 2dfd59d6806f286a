# Growth r - (4 - K^2)^2 - D pi^2 - V^2/4D of the least stable mode on a (K, r) grid.
scene: contour_map
problem: drift_channel
map: {x: K, x_min: 1.5, x_max: 2.5, n_x: 3, y: r, y_min: 9, y_max: 13, n_y: 3, threads: 1}
discretization: {N: 24}
