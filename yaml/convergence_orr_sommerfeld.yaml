# Error against run time for the Orr-Sommerfeld critical point (plane Poiseuille flow):
# Re_c at increasing N, Chebyshev and finite differences, error against Orszag's 5772.22.
# Expect: Chebyshev reaches the published digits by N = 48; finite differences need far more
# nodes (primitive variables, second-order derivatives only).
scene: convergence
problem: plane_poiseuille
state: {Re: 5800}
convergence: {solve_for: Re, K: 1.02, chebyshev_N: [24, 32, 40, 48, 64, 80], fd_N: [80, 160, 320], fd_orders: [4, 6],
              reference: 5772.22}
discretization: {method: chebyshev, N: 48}
