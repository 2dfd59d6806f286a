# Figure 6 of Wang, Jackson & Sundaresan (1997): the stability boundary in the (nubar, d/Delta)
# plane for table 2 material and a sink wall (e_w = 0.5); --set wall.e_w=0.97 gives the source
# wall's. Traced directly: the neutral point of the dominant branch (bordered system in
# omega, K, width) followed in nubar by LOCA's arclength Stepper, a safety-net spectrum at the
# end of every chunk, branch switches located and recorded.
# Expect (paper): stable for narrow channels (large d/Delta), unstable for wide ones, at every
# nubar; the stable range largest near nubar = 0.3; three branches; points A (0.15, 33.3),
# B (0.40, 33.3) and C (0.15, 66) unstable.
scene: neutral_curve
problem: granular_channel
wall: {e_w: 0.5}
neutral: {along: nubar, solve_for: width, from: 0.05, to: 0.6, mu_min: 8, mu_max: 60, chunk: 0.05, max_step: 0.02,
          K_min: 0.01, K_max: 8, n_K: 40}
discretization: {method: chebyshev, N: 64}
