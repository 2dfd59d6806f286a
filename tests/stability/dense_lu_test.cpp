// DenseLU (dense_lu.hpp) against Eigen's PartialPivLU, which under EIGEN_USE_LAPACKE_STRICT makes
// the same zgetrf call: the same factors, permutation and solves, bit for bit, only without
// PartialPivLU's L1 norm. Checked on a generic complex matrix of a bordered pencil's size
// (n = 133: N = 64, one class, one border), with vector and matrix right-hand sides and the
// adjoint solve; and the solve's residual at round-off (|A x - b| / (|A| |x|) below 1e-14).
#include <gtest/gtest.h>

#include "neutral/stability/adjoint_solve.hpp"
#include "neutral/stability/dense_lu.hpp"

namespace nc {
namespace {

Eigen::MatrixXcd generic(int rows, int cols, double phase) {
  Eigen::MatrixXcd A(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i)
      A(i, j) = std::complex<double>(std::sin(0.37 * i + 1.3 * j + phase) + (i == j ? 3.0 : 0.0), std::cos(0.71 * i * j + phase));
  return A;
}

TEST(DenseLU, SameNumbersAsPartialPivLU) {
  const int n = 133;
  const Eigen::MatrixXcd A = generic(n, n, 0.2);
  const Eigen::VectorXcd b = generic(n, 1, 0.9);
  const Eigen::MatrixXcd B = generic(n, 3, 1.7);
  const Eigen::PartialPivLU<Eigen::MatrixXcd> eigen(A);
  const DenseLU mine(A);
  EXPECT_EQ((mine.matrixLU() - eigen.matrixLU()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(mine.permutationP().indices() == eigen.permutationP().indices());
  const Eigen::VectorXcd x = mine.solve(b);
  EXPECT_EQ((x - eigen.solve(b)).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((mine.solve(B) - eigen.solve(B)).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((adjoint_solve(mine, b) - adjoint_solve(eigen, b)).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((A * x - b).norm() / (A.norm() * x.norm()), 1e-14);
  const Eigen::VectorXcd y = adjoint_solve(mine, b);
  EXPECT_LT((A.adjoint() * y - b).norm() / (A.norm() * y.norm()), 1e-14);
}

TEST(DenseLU, RefusesANonSquareMatrix) { EXPECT_THROW(DenseLU(generic(4, 3, 0.0)), std::invalid_argument); }

}  // namespace
}  // namespace nc
