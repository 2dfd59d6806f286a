# Figure 5 of Wang, Jackson & Sundaresan (1997): mean velocity ubar (22b) and volume flux
# nubar*ubar of the fully developed flow against nubar, for several channel widths, table 2
# material, e_w = 0.5 (the wall of figure 6). Each curve is one pseudo-arclength continuation
# in nubar (LOCA), not a set of separate solves.
# Expect: both rise with the width; for each width ubar peaks at one nubar and the flux at a
# second, larger nubar.
scene: base_sweep
problem: granular_channel
material: {e_p: 0.95, phi: 0.6, alpha: 1.6, nu_m: 0.65}
wall: {e_w: 0.5}
state: {width: [20, 33.3, 50, 66]}
sweep: {parameter: nubar, from: 0.02, to: 0.6, max_step: 0.02}
discretization: {method: chebyshev, N: 48}
