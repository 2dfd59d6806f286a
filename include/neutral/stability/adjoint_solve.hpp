#pragma once
// Solves with the adjoint of a factorised matrix, on the factors in place.
#include <Eigen/Dense>

namespace nc {

// x with A^H x = rhs from A's LU. Eigen's lu.adjoint().solve(rhs) nests the decomposition by
// value, a copy of the whole factorisation per solve; this runs Eigen's own three steps
// (PartialPivLU::_solve_impl_transposed: the same triangular solves in the same order, so the
// same bits) on the LU in place. LU: PartialPivLU<MatrixXcd> or DenseLU (dense_lu.hpp).
template <class LU>
Eigen::VectorXcd adjoint_solve(const LU& lu, const Eigen::VectorXcd& rhs) {
  // A = P^-1 L U, so A^H = U^H L^H P: Eigen's own _solve_impl_transposed<true>, step by step.
  Eigen::VectorXcd x = lu.matrixLU().template triangularView<Eigen::Upper>().adjoint().solve(rhs);
  lu.matrixLU().template triangularView<Eigen::UnitLower>().adjoint().solveInPlace(x);
  return lu.permutationP().transpose() * x;
}

}  // namespace nc
