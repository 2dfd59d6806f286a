#pragma once
// Eigenvalues of a pencil (A, B): A phi = Omega B phi, with B singular (wall rows), by dense
// generalized complex QZ (LAPACK zggev). Infinite eigenvalues (beta = 0, the wall rows and
// algebraic rows) are dropped: |alpha / beta| above 1e8 counts as infinite. Left eigenvectors psi satisfy psi^H A = Omega psi^H B.
#include <complex>
#include <vector>

#include <Eigen/Dense>

namespace nc {

struct Eigenpair {
  std::complex<double> omega;
  Eigen::VectorXcd right;  // empty unless asked for
  Eigen::VectorXcd left;   // empty unless asked for
};

// Finite eigenvalues sorted by decreasing real part.
std::vector<Eigenpair> generalized_eigen(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B, bool right_vectors,
                                         bool left_vectors);

}  // namespace nc
