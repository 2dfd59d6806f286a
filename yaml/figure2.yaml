# Figure 2 of Wang, Jackson & Sundaresan (1997): the fully developed flow at
# (nubar, Delta/d) = (0.15, 33.3), table 2 material, for a sink wall (e_w = 0.5) and a
# source wall (e_w = 0.97). Temperature, velocity and solids fraction across the channel.
# Expect: a dense core on the centreline; with the sink wall T rises moving away from the
# wall, then falls to its minimum at the centre; with the source wall T falls from the wall.
# Centreline velocity about 6.5 (paper, section 4).
scene: base_state
problem: granular_channel
material: {e_p: 0.95, phi: 0.6, alpha: 1.6, nu_m: 0.65}
wall: {e_w: [0.5, 0.97]}
state: {nubar: 0.15, width: 33.3}
discretization: {method: chebyshev, N: 48}
