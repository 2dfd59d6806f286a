# Figure 11 of Wang, Jackson & Sundaresan (1997): dispersion relations at point C,
# (nubar, Delta/d) = (0.15, 66), e_w = 0.5 and 0.97.
# Expect (paper): one switch of branch, near K = 2.2 for e_w = 0.5; the dominant mode
# antisymmetric at K about 3.97 (e_w = 0.5) and 4.77 (0.97), growth about 1.9, speed 10.8.
scene: dispersion
problem: granular_channel
wall: {e_w: [0.5, 0.97]}
state: {nubar: 0.15, width: 66}
dispersion: {K_min: 0.1, K_max: 8, n_K: 40, modes: 3}
discretization: {method: chebyshev, N: 64}
