# Figure 4 of Wang, Jackson & Sundaresan (1997): as figure 2 but (nubar, Delta/d) = (0.15, 66).
# Expect: the dense core occupies about the same fraction of the width as in figure 2 but is
# markedly denser; u0(Y = 0.05) about 12.2 (paper, section 4, point C).
scene: base_state
problem: granular_channel
material: {e_p: 0.95, phi: 0.6, alpha: 1.6, nu_m: 0.65}
wall: {e_w: [0.5, 0.97]}
state: {nubar: 0.15, width: 66}
discretization: {method: chebyshev, N: 48}
