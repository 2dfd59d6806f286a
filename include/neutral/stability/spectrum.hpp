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

// The same eigenvalues (no vectors) at about half the cost, to about 1e-9 relative instead of
// QZ's round-off: for a diagonal B (the problems here: zero at the wall rows) the wall rows'
// unknowns are eliminated and the rest is a standard eigenproblem (zgeev); QZ otherwise. For
// scans whose eigenvalues are only starting points (the tracer's audits refine every hump).
std::vector<Eigenpair> screening_eigenvalues(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B);

// The eigenpair nearest sigma (right and left vectors, unit norm; omega their two-sided Rayleigh
// quotient), by shift-invert iteration from one LU of A - sigma B: the same pair as the nearest
// of generalized_eigen's, for a fraction of its cost when sigma is close (the iteration
// contracts by |lambda_1 - sigma| / |lambda_2 - sigma| a step). False if the eigenvalue has not
// settled to tol relative within `iterations` steps (sigma about equally far from two).
bool eigenpair_near(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B, std::complex<double> sigma, Eigenpair& out,
                    double tol = 1e-9, int iterations = 12);

}  // namespace nc
