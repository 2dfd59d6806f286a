#pragma once
// The LU with partial pivoting of a dense complex matrix by LAPACK's zgetrf (OpenBLAS), and
// solves with it exactly as Eigen's PartialPivLU makes them (its permutation, its triangular
// solves: the same numbers). What it leaves out is the L1 norm PartialPivLU computes on every
// factorisation for rcond(): |a_ij| of each entry by hypot, at the pencils' sizes (n = 133)
// half the time of the factorisation itself. Where rcond() is wanted, PartialPivLU.
#include <Eigen/Dense>

namespace nc {

class DenseLU {
 public:
  using Permutation = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;
  DenseLU() = default;
  explicit DenseLU(Eigen::MatrixXcd A) { compute(std::move(A)); }
  void compute(Eigen::MatrixXcd A);
  // A x = b (A = P^-1 L U).
  template <class Rhs>
  Eigen::Matrix<std::complex<double>, Rhs::RowsAtCompileTime, Rhs::ColsAtCompileTime> solve(const Eigen::MatrixBase<Rhs>& b) const {
    Eigen::Matrix<std::complex<double>, Rhs::RowsAtCompileTime, Rhs::ColsAtCompileTime> x = p_ * b;
    lu_.triangularView<Eigen::UnitLower>().solveInPlace(x);
    lu_.triangularView<Eigen::Upper>().solveInPlace(x);
    return x;
  }
  const Eigen::MatrixXcd& matrixLU() const { return lu_; }
  const Permutation& permutationP() const { return p_; }
  Eigen::Index rows() const { return lu_.rows(); }

 private:
  Eigen::MatrixXcd lu_;
  Permutation p_;
};

}  // namespace nc
