#pragma once
// The neutral point of one eigenvalue branch as a minimally augmented (bordered) system.
//
// With M(Omega) = L(K) - Omega B in one symmetry class and border vectors b, c,
//
//     [ M    b ] [phi]   [0]        [ M^H  c ] [psi]   [0]
//     [ c^H  0 ] [ g ] = [1],       [ b^H  0 ] [ h ] = [1],
//
// g(Omega, K, mu) vanishes exactly where Omega is an eigenvalue; both systems share one LU.
// dg/ds = -psi^H (dM/ds) phi, and the eigenvalue's sensitivity dOmega/dK = psi^H L_K phi /
// psi^H B phi. Unknowns z = (omega, K, mu), Omega = i omega, mu one parameter (e.g. the
// width); equations
//
//     F(z) = ( Re g, Im g, Re dOmega/dK ) = 0        (neutral, and K optimal).
//
// The base state is solved inside each evaluation, warm-started from the last one, and kept
// with its pencil in a PencilCache that the tracer shares with the branch's competitors.
// g_omega and g_K are exact (adjoint). solve()'s third row is exact too: phi_s = -A^-1 [M_s phi;
// 0], psi_s = -A^-H [M_s^H psi; 0] (A bordered, M_omega = -i B, M_K = L_K: back-substitutions),
// d Omega_K/ds = (psi_s^H L_K phi + psi^H L_K phi_s + psi^H (L_K)_s phi - Omega_K (psi_s^H B phi
// + psi^H B phi_s)) / psi^H B phi, (L_K)_K = 2 L2; jacobian() (LOCA's) keeps central
// differences there (an LU each), so that the tracer's steps stay where they were. A parameter's column (mu, or the
// continuation parameter for LOCA) moves the base state along its tangent dx/dp = -F_x^-1 F_p
// (implicit function theorem, AD for F_p, the base Jacobian factored once per point) instead
// of re-solving it: one assembly of the moved pencil per parameter.
#include <memory>
#include <vector>

#include "neutral/stability/bordered.hpp"
#include "neutral/stability/pencil_cache.hpp"
#include "neutral/stability/stability_point.hpp"

namespace nc {

struct NeutralEvaluation {
  Eigen::Vector3d F;
  cd g, omega_K;
  cd psi_B_phi;               // psi^H B phi
  Eigen::VectorXcd phi, psi;  // in the class, on the half grid
  // The bordered matrix's LU at this evaluation: the Jacobian's exact omega and K columns are
  // back-substitutions with it.
  std::shared_ptr<DenseLU> lu;
};

struct NeutralPoint {
  double omega = 0, K = 0, mu = 0;  // the solution; the last iterate if not converged
  Symmetry symmetry = Symmetry::Symmetric;
  std::vector<double> p;            // parameters at the point (mu included)
  std::vector<double> residuals;    // max-norm of F at each Newton iterate
  bool converged = false;
  std::string message;
  double speed() const { return -omega / K; }
};

class NeutralSystem {
 public:
  NeutralSystem(const PdeProblem& problem, const Grid& grid, std::vector<double> p, int mu_index, Symmetry s);
  // The same on a cache shared with other systems at the same points.
  NeutralSystem(std::shared_ptr<PencilCache> cache, std::vector<double> p, int mu_index, Symmetry s);

  void set_parameter(int index, double value);   // another fixed parameter (e.g. nubar)
  const std::vector<double>& parameters() const { return p_; }
  // Borders from a mode's right and left eigenvectors (class, half grid).
  void set_borders(const Eigen::VectorXcd& right, const Eigen::VectorXcd& left);

  NeutralEvaluation evaluate(const Eigen::Vector3d& z);
  // The same at the given class pencil (the base state already chosen).
  NeutralEvaluation evaluate_at(const Pencil& P, double omega, double K) const;
  // dF/dz at z: every column by back-substitution with at's LU (no LU of its own).
  Eigen::Matrix3d jacobian(const Eigen::Vector3d& z, const NeutralEvaluation& at);
  // dF/dp_k at z (k any parameter, not a base unknown): the pencil moved along the base
  // tangent, F's change to first order in it by back-substitution with at's LU.
  Eigen::Vector3d parameter_column(const Eigen::Vector3d& z, const NeutralEvaluation& at, int k);
  // The same from the moved pencil's own LU (one more LU): parameter_column's check.
  Eigen::Vector3d parameter_column_by_moved_lu(const Eigen::Vector3d& z, const NeutralEvaluation& at, int k);
  // The parameters at z (mu set) and the cache holding its base state and pencils.
  std::vector<double> parameters_at(double mu) const;
  PencilCache& cache() { return *cache_; }
  const Eigen::VectorXcd& right_border() const { return c_; }
  const Eigen::VectorXcd& left_border() const { return b_; }
  // Newton from z0; on success the borders are updated to the converged eigenvectors.
  NeutralPoint solve(Eigen::Vector3d z0, double tol = 1e-10, int max_iterations = 25);

  Symmetry symmetry() const { return s_; }
  int mu_index() const { return mu_; }
  const BaseSystem& system() const { return cache_->system(); }

 private:
  const Pencil& pencil_at(double mu);
  std::shared_ptr<PencilCache> cache_;
  const PdeProblem& problem_;
  std::vector<double> p_;
  int mu_;
  Symmetry s_;
  Eigen::VectorXcd b_, c_;
};

// The critical point of the branch of the least stable mode at the guess (p, K), in class
// `only` if given: eigenvectors from the dense solve as borders, then Newton on (omega, K, mu).
NeutralPoint solve_critical_point(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p, int mu_index,
                                  double K, const Symmetry* only = nullptr);
// The same on the branch through the raw eigenvalue nearest `target` in class s (no
// resolution check: for convergence studies, where coarse grids are the point).
NeutralPoint solve_critical_point_near(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                       int mu_index, double K, Symmetry s, cd target);

}  // namespace nc
