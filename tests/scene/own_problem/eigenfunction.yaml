# The symmetric mode u = cos(pi Y) exp(i K X) at K = 2.
scene: eigenfunction
problem: swift_hohenberg_channel
panels:
  - {K: 2, r: 12}
  - {K: 1.5, r: 10, symmetry: A}
eigenfunction: {n_X: 9, n_Y: 9}
discretization: {N: 24}
