#pragma once
// The gradient of a neutral boundary in the problem's fixed parameters, by the implicit
// function theorem on the bordered system (neutral_system.hpp); no neutral point is re-solved
// at a moved parameter.
//
// Finite K. A neutral point with optimal K solves g(omega, K, mu; p) = 0 (complex) and
// Re dOmega/dK = 0. Hold K fixed: g = 0 defines omega(p) and mu(p), and since Re Omega is
// stationary in K there, the critical value's derivative does not see dK/dp at first order:
//
//     [ Re g_omega   Re g_mu ] [ domega/dp ]     [ Re g_p ]
//     [ Im g_omega   Im g_mu ] [ dmu_c/dp  ] = - [ Im g_p ],
//
// g_s = -psi^H (dM/ds) phi (the bordered system's adjoint identity, exact for fixed borders),
// g_omega = i psi^H B phi. dM/ds is the derivative of M = L(K) - i omega B along the base
// state's tangent, (x0 + s dx0/ds, p + s e_s) with dx0/ds = -F_x^-1 F_s (AD for F_s and the
// base Jacobian factored once per point: PencilCache::tangent, one back-substitution per
// parameter). (dM/ds) phi is never assembled: M phi is the directional derivative of the
// problem's residual along phi (AD, one pair of directions: apply_operator), and its derivative
// in s a Richardson-extrapolated central difference of M phi along the tangent (error
// O(h^4); four residual sweeps of the half grid per parameter).
//
// Long wave. A long-wave row solves a2(mu; p) = 0 (long_wave.hpp): dmu_c/dp = -a2_p / a2_mu,
// each a2 derivative exact: the class pencil's derivative along the base tangent by
// second-order AD (PencilCache::class_pencil_derivatives), pushed through the expansion in
// forward mode (LongWaveSeries::derivative). No difference step.
//
// Contract: the point is at the grid and parameters of the cache; the result is finite or
// `converged` is false with a message naming the point and the last residual.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/neutral/neutral_system.hpp"

namespace nc {

// The parameters a boundary's gradient is taken in: every parameter whose YAML path lies in
// the `material.` or `wall.` section (fixed properties of the problem, not its state).
std::vector<int> gradient_parameters(const PdeProblem& problem);

// (L(K) - Omega B) v for the full-grid vector v (field-major, as linearize) at the base state
// (x, p), p with or without its base unknowns (taken from x), matrix-free: each node's residual
// differentiated along v by AD. Rows of nodes below first_node are zero. Wall-row variant 0.
Eigen::VectorXcd apply_operator(const BaseSystem& system, const Eigen::VectorXd& x, const std::vector<double>& p,
                                cd Omega, double K, const Eigen::VectorXcd& v, int first_node = 0);

struct BoundaryGradient {
  std::vector<int> parameters;  // indices p_k
  std::vector<double> dmu_dp;   // d mu_c / d p_k, in the order of `parameters`
  double residual = 0;          // max-norm of the neutral system where the gradient was taken
  bool converged = false;
  std::string message;
};

// At a finite-K neutral point z = (omega, K, mu) of ns (ns's borders near the point's null
// vectors): the point polished by ns.solve (usually no step), then the IFT above.
BoundaryGradient finite_k_gradient(NeutralSystem& ns, const Eigen::Vector3d& z, const std::vector<int>& parameters);

// At a converged critical point (solve_critical_point): borders from the eigenpair of its class
// pencil nearest i omega (shift-invert; a dense eigensolve where that does not settle), then
// finite_k_gradient.
BoundaryGradient critical_point_gradient(const PdeProblem& problem, const Grid& grid, const NeutralPoint& np, int mu,
                                         const std::vector<int>& parameters);

// At a long-wave point (a2 = 0 at p, unknown mu in class `s`); q0 chooses the expansion's
// branch when L0 has several null vectors (empty: the branch with the smallest |a2|), and is
// replaced by this point's q0 (the next row's guess).
BoundaryGradient long_wave_gradient(PencilCache& cache, const std::vector<double>& p, int mu, Symmetry s,
                                    const std::vector<int>& parameters, Eigen::VectorXcd& q0);

// One strand of a curve's gradient rows: each row re-solved warm on `grid` from the strand's
// last row, on one cache that starts warm from `seed`; per branch the borders (finite K) or the
// mass mode (long wave) of its last row (a branch's first row takes its borders from the
// eigenpair nearest its i omega). row() throws where the row's gradient does.
class GradientStrand {
 public:
  GradientStrand(const PdeProblem& problem, const Grid& grid, std::vector<double> p, int along, int mu,
                 std::vector<int> parameters, const BaseState& seed);
  BoundaryGradient row(const CurvePoint& r);

 private:
  std::shared_ptr<PencilCache> cache_;
  std::vector<double> p_;
  int along_, mu_;
  std::vector<int> parameters_;
  std::map<int, std::unique_ptr<NeutralSystem>> systems_;  // finite-K branches: warm borders
  std::map<int, Eigen::VectorXcd> mass_modes_;             // long-wave branches: the last q0
};

// The base state every strand of a curve's gradients starts warm from: its first row's, solved
// cold (as PencilCache::at solves a first state). Throws if the row is not admissible.
BaseState gradient_seed(const PdeProblem& problem, const Grid& grid, std::vector<double> p, int along, int mu,
                        const CurvePoint& first);

// Every row of a traced curve: d mu_c / d p_k for the rows in order, in two fixed strands (the
// even and the odd rows, on two threads unless case_threads() is 1; the same numbers either
// way), each row re-solved warm on `grid` from the previous row of its strand (a strand's first
// row of a branch takes its borders from the eigenpair nearest its i omega). Throws SolveError
// naming the first failed row (curve order) and its last residual.
std::vector<BoundaryGradient> curve_gradients(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                              int along, int mu, const NeutralCurve& curve,
                                              const std::vector<int>& parameters);

// A switch's movement: with branch 1 neutral at mu = m1(along, p) and branch 2 at m2(along, p),
// the switch (m1 = m2) moves by d along/dp = -(m1_p - m2_p) / (m1_along - m2_along) and its
// mu by m1_p + m1_along d along/dp. Inputs: each branch's gradient in {along, p_k...} at the
// switch (the first entry in `along`).
struct SwitchGradient {
  std::vector<double> dalong_dp, dmu_dp;
};
SwitchGradient switch_gradient(const BoundaryGradient& from, const BoundaryGradient& to);

}  // namespace nc
