# Figure 7 of Wang, Jackson & Sundaresan (1997): dispersion relations at point A,
# (nubar, Delta/d) = (0.15, 33.3), table 2 material, sink (e_w = 0.5) and source (0.97) walls.
# Growth rate Re(Omega) and speed -Im(Omega)/K of the least stable modes of each symmetry
# class against K.
# Expect (paper): the dominant mode symmetric, K about 0.68 (e_w = 0.5) and 0.52 (0.97, figure
# 14's caption), speed about 7; the least stable mode turns antisymmetric near K = 2.2.
scene: dispersion
problem: granular_channel
wall: {e_w: [0.5, 0.97]}
state: {nubar: 0.15, width: 33.3}
dispersion: {K_min: 0.05, K_max: 4, n_K: 40, modes: 3}
discretization: {method: chebyshev, N: 64}
