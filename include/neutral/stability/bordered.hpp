#pragma once
// The bordered (minimally augmented) form of an eigenvalue problem of a class pencil: with
// M = L(K) - Omega B and border vectors b (near the left null vector), c (near the right one),
//
//     [ M    b ] [phi]   [0]        [ M^H  c ] [psi]   [0]
//     [ c^H  0 ] [ g ] = [1],       [ b^H  0 ] [ h ] = [1],
//
// g(Omega, K) vanishes exactly where Omega is an eigenvalue at K; one LU serves both systems.
// g is analytic in Omega with dg/dOmega = psi^H B phi, dg/dK = -psi^H L_K phi, and at g = 0
// the eigenvalue's sensitivity is Omega_K = psi^H L_K phi / psi^H B phi.
#include <Eigen/Dense>

#include "neutral/stability/dense_lu.hpp"
#include "neutral/stability/pencil.hpp"

namespace nc {

struct BorderedSolve {
  cd g, omega_K;                 // omega_K: psi^H L_K phi / psi^H B phi (exact at g = 0)
  cd psi_B_phi;                  // psi^H B phi
  Eigen::VectorXcd phi, psi;     // right and left (near-)null vectors
  DenseLU lu;                    // of the bordered matrix, for further solves
};

BorderedSolve bordered_solve(const Pencil& P, cd Omega, double K, const Eigen::VectorXcd& b, const Eigen::VectorXcd& c);

// The second derivative of the eigenvalue in K at a converged solve (g = 0): with phi_K from
// M phi_K = -(L_K - Omega_K B) phi (one back-substitution with the same LU),
// Omega_KK = psi^H (2 L2 phi + 2 (L_K - Omega_K B) phi_K) / psi^H B phi.
cd second_K_derivative(const Pencil& P, const BorderedSolve& s, double K);

}  // namespace nc
