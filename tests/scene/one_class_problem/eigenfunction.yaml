# The n = 1 mode exp(V Y / 2D) sin(pi (Y + 1/2)) exp(i K X) at K = 2 (V / 2D = 1).
scene: eigenfunction
problem: drift_channel
panels:
  - {K: 2, r: 12}
eigenfunction: {n_X: 9, n_Y: 11}
discretization: {N: 24}
