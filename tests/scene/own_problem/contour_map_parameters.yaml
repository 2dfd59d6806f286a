# The dominant growth r - D pi^2 (at K = 2) on a (D, r) grid, K scanned.
scene: contour_map
problem: swift_hohenberg_channel
map: {x: D, x_min: 0.8, x_max: 1.2, n_x: 2, y: r, y_min: 9, y_max: 11, n_y: 2, K_min: 1, K_max: 3, n_K: 9, threads: 1}
discretization: {N: 24}
