# Rayleigh-Benard convection between rigid plates (Boussinesq), Pr = 1: the critical Rayleigh
# number and wavenumber of the stationary onset by the same bordered neutral system as
# granular flow (Omega = i omega with omega -> 0).
# Expect (Reid & Harris 1958; Chandrasekhar 1961): Ra_c = 1707.762, k_c = 3.1163.
scene: critical_point
problem: rayleigh_benard
state: {Ra: 1700}
material: {Pr: 1}
critical: {solve_for: Ra, K: 3.1, symmetry: S}
discretization: {method: chebyshev, N: 32}
