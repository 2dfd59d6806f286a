# Figure 9 of Wang, Jackson & Sundaresan (1997): dispersion relations at point B,
# (nubar, Delta/d) = (0.40, 33.3), e_w = 0.5 and 0.97.
# Expect (paper): switches between four branches; the dominant mode symmetric at K about 0.13
# (e_w = 0.5) and 0.17 (0.97) (figure 14's caption; the text rounds it to 0.2), growth below
# 0.3, speed 1.4 at K = 0.2.
scene: dispersion
problem: granular_channel
wall: {e_w: [0.5, 0.97]}
state: {nubar: 0.40, width: 33.3}
dispersion: {K_min: 0.02, K_max: 4.5, n_K: 46, modes: 3}
discretization: {method: chebyshev, N: 64}
