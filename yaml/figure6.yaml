# Figure 6 of Wang, Jackson & Sundaresan (1997): the stability boundary in the (nubar, d/Delta)
# plane for table 2 material and a sink wall (e_w = 0.5). Traced directly: the neutral point of
# the dominant branch (bordered system in omega, K, width) followed in nubar by LOCA's
# arclength Stepper, every competing hump and the long-wave mass mode followed at each row,
# switches solved as codimension-2 points, audits (full spectra at N = 48) every 0.1 in nubar.
# Long-wave rows solve a2 = 0 exactly. --set wall.e_w=0.97 gives the source wall's boundary
# (its long-wave onset turns into a finite-K one at nubar 0.1092, where a4 = 0).
# Expect (paper): stable for narrow channels (large d/Delta), unstable for wide ones, at every
# nubar; the stable range largest near nubar = 0.3; three branches; points A (0.15, 33.3),
# B (0.40, 33.3) and C (0.15, 66) unstable.
scene: neutral_curve
problem: granular_channel
wall: {e_w: 0.5}
neutral: {along: nubar, solve_for: width, from: 0.05, to: 0.6, mu_min: 8, mu_max: 60, chunk: 0.1, max_step: 0.02,
          K_min: 0.01, K_max: 8, n_K: 40}
discretization: {method: chebyshev, N: 64}
