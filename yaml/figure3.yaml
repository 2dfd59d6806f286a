# Figure 3 of Wang, Jackson & Sundaresan (1997): as figure 2 but (nubar, Delta/d) = (0.40, 33.3).
# Expect: density higher all across the channel, approaching 0.6 at the centre (a near-packed
# plug that deforms little, so the velocity profile is flattened across it); u0(Y = 0.2)
# about 4.4 (paper, section 4, point B).
scene: base_state
problem: granular_channel
material: {e_p: 0.95, phi: 0.6, alpha: 1.6, nu_m: 0.65}
wall: {e_w: [0.5, 0.97]}
state: {nubar: 0.40, width: 33.3}
discretization: {method: chebyshev, N: 48}
