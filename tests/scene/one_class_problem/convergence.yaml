scene: convergence
problem: drift_channel
state: {r: 10}
convergence: {solve_for: r, K: 1.9, chebyshev_N: [16, 24], fd_N: [40], fd_orders: [4]}
