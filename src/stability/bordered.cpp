#include "neutral/stability/bordered.hpp"
#include "neutral/stability/adjoint_solve.hpp"
#include "neutral/core/work_counters.hpp"

namespace nc {

BorderedSolve bordered_solve(const Pencil& P, cd Omega, double K, const Eigen::VectorXcd& b, const Eigen::VectorXcd& c) {
  const int m = P.size();
  Eigen::MatrixXcd A(m + 1, m + 1);
  A.topLeftCorner(m, m) = P.L(K);
  A.topLeftCorner(m, m) -= Omega * P.B.cast<cd>();
  A.topRightCorner(m, 1) = b;
  A.bottomLeftCorner(1, m) = c.adjoint();
  A(m, m) = 0.0;
  BorderedSolve s;
  ++work_counters().bordered_lus;
  s.lu.compute(std::move(A));
  Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(m + 1);
  rhs(m) = 1.0;
  const Eigen::VectorXcd x = s.lu.solve(rhs);
  const Eigen::VectorXcd y = adjoint_solve(s.lu, rhs);
  s.phi = x.head(m);
  s.g = x(m);
  s.psi = y.head(m);
  s.psi_B_phi = s.psi.dot(P.B * s.phi);  // dot() conjugates its left argument
  s.omega_K = s.psi.dot(P.dL(K) * s.phi) / s.psi_B_phi;
  return s;
}

cd second_K_derivative(const Pencil& P, const BorderedSolve& s, double K) {
  const int m = P.size();
  const Eigen::VectorXcd r = P.dL(K) * s.phi - s.omega_K * (P.B * s.phi);
  Eigen::VectorXcd rhs(m + 1);
  rhs.head(m) = -r;
  rhs(m) = 0.0;
  const Eigen::VectorXcd phi_K = s.lu.solve(rhs).head(m);
  const Eigen::VectorXcd t = 2.0 * (P.L2 * s.phi) + 2.0 * (P.dL(K) * phi_K - s.omega_K * (P.B * phi_K));
  return s.psi.dot(t) / s.psi_B_phi;
}

}  // namespace nc
