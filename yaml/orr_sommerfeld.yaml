# Plane Poiseuille flow U = 1 - y^2 (Orr-Sommerfeld): the critical Reynolds number, its
# wavenumber and wave speed, by the same bordered neutral system as granular flow (Newton on
# Re g = Im g = Re dOmega/dalpha = 0 in (omega, alpha, Re)).
# Expect (Orszag 1971): Re_c = 5772.22, alpha_c = 1.02056, c = 0.264.
scene: critical_point
problem: plane_poiseuille
state: {Re: 5800}
critical: {solve_for: Re, K: 1.02, symmetry: S}
discretization: {method: chebyshev, N: 64}
