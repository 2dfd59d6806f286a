#include "neutral/stability/dense_lu.hpp"

#include <stdexcept>
#include <vector>

namespace nc {

void DenseLU::compute(Eigen::MatrixXcd A) {
  if (A.rows() != A.cols()) throw std::invalid_argument("DenseLU: the matrix is not square");
  lu_ = std::move(A);
  const lapack_int n = static_cast<lapack_int>(lu_.rows());
  std::vector<lapack_int> ipiv(static_cast<size_t>(n));
  // The call Eigen's LAPACKE path makes (PartialPivLU_LAPACKE.h): the same factors. A singular
  // matrix (info > 0) is factorised all the same, as PartialPivLU does.
  if (n > 0 && LAPACKE_zgetrf(LAPACK_COL_MAJOR, n, n, reinterpret_cast<lapack_complex_double*>(lu_.data()), n, ipiv.data()) < 0)
    throw std::invalid_argument("DenseLU: zgetrf refused its arguments");
  Eigen::Transpositions<Eigen::Dynamic, Eigen::Dynamic, int> t(n);
  for (lapack_int i = 0; i < n; ++i) t.indices()(i) = ipiv[static_cast<size_t>(i)] - 1;
  p_ = t;
}

}  // namespace nc
