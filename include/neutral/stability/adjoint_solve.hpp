#pragma once
// Solves with the adjoint of a factorised matrix, on the factors in place.
#include <Eigen/Dense>

namespace nc {

// x with A^H x = rhs from A's LU. Eigen's lu.adjoint().solve(rhs) nests the decomposition by
// value, a copy of the whole factorisation per solve; this runs Eigen's own three steps
// (PartialPivLU::_solve_impl_transposed: the same triangular solves in the same order, so the
// same bits) on the LU in place.
Eigen::VectorXcd adjoint_solve(const Eigen::PartialPivLU<Eigen::MatrixXcd>& lu, const Eigen::VectorXcd& rhs);

}  // namespace nc
