# Figure 6 of Wang, Jackson & Sundaresan (1997) the paper's way: the growth rate of the
# dominant mode (the largest Re Omega over K and both symmetry classes, from full spectra) on a
# grid of (nubar, d/Delta), drawn as contours, sink wall e_w = 0.5. The independent check of
# yaml/figure6.yaml: its zero contour must lie on the traced neutral curve.
# Expect: stable (negative) for narrow channels (large d/Delta), unstable for wide ones, the
# stable range reaching lowest d/Delta near nubar = 0.3.
scene: contour_map
problem: granular_channel
wall: {e_w: 0.5}
map: {x: nubar, x_min: 0.05, x_max: 0.6, n_x: 12, y: d_over_delta, y_min: 0.02, y_max: 0.09, n_y: 8, n_K: 30}
discretization: {method: chebyshev, N: 64}
