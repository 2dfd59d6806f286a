#include "neutral/stability/sparse_spectrum.hpp"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/UmfPackSupport>

namespace nc {

using cd = std::complex<double>;

std::vector<Eigenpair> eigen_near_shifts(const Eigen::SparseMatrix<cd>& A, const Eigen::SparseMatrix<cd>& B,
                                         const std::vector<cd>& shifts, int per_shift, int krylov) {
  const int n = static_cast<int>(A.rows());
  const int m = std::min(krylov, n - 1);
  const double normA = [&] {
    double s = 0;
    for (int k = 0; k < A.outerSize(); ++k)
      for (Eigen::SparseMatrix<cd>::InnerIterator it(A, k); it; ++it) s = std::max(s, std::abs(it.value()));
    return s;
  }();
  std::vector<Eigenpair> out;
  for (const cd sigma : shifts) {
    Eigen::SparseMatrix<cd> M = A - sigma * B;
    M.makeCompressed();
    Eigen::UmfPackLU<Eigen::SparseMatrix<cd>> lu(M);
    if (lu.info() != Eigen::Success) throw std::runtime_error("UMFPACK could not factor A - sigma B");
    Eigen::MatrixXcd V = Eigen::MatrixXcd::Zero(n, m + 1), H = Eigen::MatrixXcd::Zero(m + 1, m);
    V.col(0) = Eigen::VectorXcd::Ones(n).normalized();
    int steps = m;
    for (int j = 0; j < m; ++j) {
      const Eigen::VectorXcd Bv = B * V.col(j);
      Eigen::VectorXcd w = lu.solve(Bv);
      for (int pass = 0; pass < 2; ++pass)  // Gram-Schmidt twice: orthogonality to round-off
        for (int i = 0; i <= j; ++i) {
          const cd h = V.col(i).dot(w);
          H(i, j) += h;
          w -= h * V.col(i);
        }
      H(j + 1, j) = w.norm();
      if (std::abs(H(j + 1, j)) < 1e-14) {
        steps = j + 1;
        break;
      }
      V.col(j + 1) = w / H(j + 1, j);
    }
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(H.topLeftCorner(steps, steps));
    std::vector<int> order(steps);
    for (int i = 0; i < steps; ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return std::abs(es.eigenvalues()(a)) > std::abs(es.eigenvalues()(b)); });
    int taken = 0;
    for (int i : order) {
      if (taken >= per_shift) break;
      const cd theta = es.eigenvalues()(i);
      if (std::abs(theta) == 0.0) continue;
      Eigenpair e;
      e.omega = sigma + 1.0 / theta;
      e.right = V.leftCols(steps) * es.eigenvectors().col(i);
      const double res = (A * e.right - e.omega * (B * e.right)).norm() / (normA * e.right.norm());
      if (res > 1e-8) continue;
      bool duplicate = false;
      for (const auto& o : out) duplicate = duplicate || std::abs(o.omega - e.omega) < 1e-9 * std::max(1.0, std::abs(e.omega));
      if (!duplicate) out.push_back(std::move(e));
      ++taken;
    }
  }
  std::sort(out.begin(), out.end(), [](const Eigenpair& a, const Eigenpair& b) { return a.omega.real() > b.omega.real(); });
  return out;
}

}  // namespace nc
