#pragma once
// The eigenvalue of A phi = lambda B phi nearest a shift sigma by inverse iteration on one LU of
// A - sigma B (dense or sparse: the caller factors): x <- (A - sigma B)^-1 B x converges to the
// eigenvector of the eigenvalue nearest sigma, at the rate |lambda_1 - sigma| / |lambda_2 - sigma|.
// Cheaper than a full spectrum when sigma is already close (a check grid, a refinement).
#include <cmath>
#include <complex>

#include <Eigen/Dense>

namespace nc {

// Stops when lambda moves by less than 1e-3 tol |sigma| + 1e-13; HUGE_VAL if the iteration
// breaks down. The last iterate is left in *vector if given.
template <class LU, class BMatrix>
std::complex<double> inverse_iteration(const LU& lu, const BMatrix& B, std::complex<double> sigma, double tol,
                                       int iterations, Eigen::VectorXcd* vector = nullptr) {
  using cd = std::complex<double>;
  Eigen::VectorXcd x = Eigen::VectorXcd::Ones(B.rows());
  cd lambda = sigma;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::VectorXcd Bx = B * x;  // a plain vector: Eigen's UMFPACK solve takes no expression
    const Eigen::VectorXcd y = lu.solve(Bx);
    const cd mu = x.dot(y) / x.squaredNorm();  // approximates 1/(lambda - sigma)
    if (std::abs(mu) == 0.0 || !std::isfinite(std::abs(mu))) return cd(HUGE_VAL, 0);
    const cd next = sigma + 1.0 / mu;
    x = y / y.norm();
    if (std::abs(next - lambda) <= 1e-3 * tol * std::abs(sigma) + 1e-13) {
      lambda = next;
      break;
    }
    lambda = next;
  }
  if (vector) *vector = x;
  return lambda;
}

}  // namespace nc
