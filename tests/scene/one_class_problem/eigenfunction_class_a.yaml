# Refused (exit 2): the problem has one class, S.
scene: eigenfunction
problem: drift_channel
panels:
  - {K: 2, symmetry: A}
discretization: {N: 24}
