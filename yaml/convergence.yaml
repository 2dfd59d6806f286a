# Error against run time for granular flow at point A's nubar (0.15), e_w = 0.5: the critical
# width of the symmetric finite-K branch (bordered Newton in omega, K, width) at increasing N,
# Chebyshev and finite differences of orders 2, 4 and 6, each with its wall time; error
# against the finest Chebyshev value.
# Expect: Chebyshev converges exponentially (to 1e-9 by N = 64), finite differences at their
# order; the critical width near 28.665.
scene: convergence
problem: granular_channel
wall: {e_w: 0.5}
state: {nubar: 0.15, width: 28.7}
convergence: {solve_for: width, K: 0.62, chebyshev_N: [16, 24, 32, 40, 48, 64, 80], fd_N: [40, 80, 160],
              fd_orders: [2, 4, 6]}
discretization: {method: chebyshev, N: 48}
