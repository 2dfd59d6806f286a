# Error against run time for the Rayleigh-Benard critical point (rigid plates, Pr = 1): Ra_c at
# increasing N, Chebyshev and finite differences, against Reid & Harris's 1707.762 (1958;
# Chandrasekhar 1961). Expect: Chebyshev gives 1707.761777 from N = 16 on (the published
# value's 7 digits; its error column is then the rounding of 1707.762, 1.3e-7); finite
# differences of order 4 reach it by N = 160 (1707.76041 at 40, 1707.76170 at 80, 1707.76177
# at 160, about 10 s).
scene: convergence
problem: rayleigh_benard
state: {Ra: 1700}
material: {Pr: 1}
convergence: {solve_for: Ra, K: 3.1, chebyshev_N: [16, 24, 32, 48], fd_N: [40, 80, 160], fd_orders: [4],
              reference: 1707.762}
discretization: {method: chebyshev, N: 32}
