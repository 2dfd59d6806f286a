# Plane Poiseuille flow U = 1 - y^2 (Orr-Sommerfeld): the growth rate of the least stable mode
# on a grid of (alpha, Re) by brute force (full spectra at every point, both classes), drawn as
# contours: the independent check of yaml/orr_sommerfeld_curve.yaml, whose neutral curve is
# this map's zero contour. The grid brackets the critical point of Orszag (1971),
# Re_c = 5772.22 at alpha_c = 1.02056: alpha in steps of 0.02 through 1.02, Re in steps of 200.
# Expect: stable (negative growth) at every alpha for Re <= 5600; at Re = 5800 unstable in a
# narrow band around alpha = 1.02 only; the band widening with Re; the unstable mode symmetric
# (the Tollmien-Schlichting wave).
scene: contour_map
problem: plane_poiseuille
map: {x: alpha, x_min: 0.9, x_max: 1.14, n_x: 13, y: Re, y_min: 5000, y_max: 7000, n_y: 11, threads: 2}
discretization: {method: chebyshev, N: 64}
