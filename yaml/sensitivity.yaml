# Section 5 of Wang, Jackson & Sundaresan (1997): how the stability boundary of figure 6 moves
# with the particle-particle and particle-wall restitution coefficients e_p and e_w.
# The answer from one curve: figure 6's boundary from nubar 0.05 to 0.33 (both its switches and
# the most stable point, the A -> long-wave switch) traced once at e_p = 0.95, e_w = 0.5 with
# its gradient in every material and wall parameter; movement.csv says how far the most stable
# point and each switch move per 0.01 of e_p, e_w, phi', alpha and nu_m (first order).
# Families only where the change is too large for first order: e_p = 0.97 (the most stable
# width rises by a quarter, onto another antisymmetric hump) and e_p = 1 (no boundary below
# width 80), each drawn beside its first-order prediction from the reference curve.
# Expect (paper): the stable domain grows with e_p; at e_p = 1 the flow is stable at every
# width tried; the boundary is "remarkably insensitive" to e_w.
scene: sensitivity
problem: granular_channel
wall: {e_w: 0.5}
neutral: {along: nubar, solve_for: width, from: 0.05, to: 0.33, mu_min: 8, mu_max: 60, chunk: 0.1, max_step: 0.02,
          K_min: 0.01, K_max: 8, n_K: 40}
sensitivity: {e_p: [0.97, 1.0], gradient: true, delta: 0.01, steps: 0}
discretization: {method: chebyshev, N: 64}
