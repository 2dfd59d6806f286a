#include "neutral/stability/spectrum.hpp"
#include "neutral/core/work_counters.hpp"

#include <algorithm>
#include <stdexcept>

extern "C" void zggev_(const char* jobvl, const char* jobvr, const int* n, std::complex<double>* a, const int* lda,
                       std::complex<double>* b, const int* ldb, std::complex<double>* alpha, std::complex<double>* beta,
                       std::complex<double>* vl, const int* ldvl, std::complex<double>* vr, const int* ldvr,
                       std::complex<double>* work, const int* lwork, double* rwork, int* info, size_t, size_t);

namespace nc {

std::vector<Eigenpair> generalized_eigen(const Eigen::MatrixXcd& A0, const Eigen::MatrixXcd& B0, bool right, bool left) {
  ++work_counters().dense_spectra;
  const int n = static_cast<int>(A0.rows());
  Eigen::MatrixXcd A = A0, B = B0;
  Eigen::VectorXcd alpha(n), beta(n);
  Eigen::MatrixXcd VL(left ? n : 1, left ? n : 1), VR(right ? n : 1, right ? n : 1);
  const char jl = left ? 'V' : 'N', jr = right ? 'V' : 'N';
  const int ldvl = static_cast<int>(VL.rows()), ldvr = static_cast<int>(VR.rows());
  int info = 0, lwork = -1;
  std::complex<double> wq;
  Eigen::VectorXd rwork(8 * n);
  zggev_(&jl, &jr, &n, A.data(), &n, B.data(), &n, alpha.data(), beta.data(), VL.data(), &ldvl, VR.data(), &ldvr, &wq,
         &lwork, rwork.data(), &info, 1, 1);
  lwork = static_cast<int>(wq.real());
  Eigen::VectorXcd work(lwork);
  zggev_(&jl, &jr, &n, A.data(), &n, B.data(), &n, alpha.data(), beta.data(), VL.data(), &ldvl, VR.data(), &ldvr,
         work.data(), &lwork, rwork.data(), &info, 1, 1);
  if (info != 0) throw std::runtime_error("zggev failed, info = " + std::to_string(info));
  std::vector<Eigenpair> out;
  for (int k = 0; k < n; ++k) {
    // beta = 0 up to round-off: an infinite eigenvalue of the singular B (wall rows, algebraic
    // rows such as continuity). Round-off can leave such a beta at 1e-10 |alpha|, so every
    // |Omega| above 1e8 is taken as infinite: no dimensionless rate of the problems here
    // comes within five orders of magnitude of it.
    if (std::abs(beta(k)) <= 1e-8 * std::abs(alpha(k))) continue;
    Eigenpair e;
    e.omega = alpha(k) / beta(k);
    if (right) e.right = VR.col(k);
    if (left) e.left = VL.col(k);
    out.push_back(std::move(e));
  }
  std::sort(out.begin(), out.end(), [](const Eigenpair& a, const Eigenpair& b) { return a.omega.real() > b.omega.real(); });
  return out;
}

bool eigenpair_near(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B, std::complex<double> sigma, Eigenpair& out,
                    double tol, int iterations) {
  using cd = std::complex<double>;
  // An exact eigenvalue as the shift would leave a zero pivot.
  sigma += 1e-10 * std::max(std::abs(sigma), 1.0);
  ++work_counters().shift_inverts;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(A - sigma * B);
  const auto lu_h = lu.adjoint();
  const int n = static_cast<int>(A.rows());
  Eigen::VectorXcd x(n), y(n);
  // Not the ones vector: a symmetry class's start must not be orthogonal to the mode.
  for (int k = 0; k < n; ++k) x(k) = cd(std::cos(1.7 * k + 0.3), std::sin(0.9 * k + 0.1));
  y = x;
  cd lambda = sigma;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::VectorXcd xn = lu.solve(B * x);
    const cd mu = x.dot(xn) / x.squaredNorm();  // about 1 / (lambda - sigma)
    if (!(std::abs(mu) > 0) || !std::isfinite(std::abs(mu))) return false;
    const cd next = sigma + 1.0 / mu;
    x = xn / xn.norm();
    y = lu_h.solve(B.adjoint() * y);
    y /= y.norm();
    const bool settled = it > 0 && std::abs(next - lambda) <= tol * std::max(std::abs(next), 1.0);
    lambda = next;
    if (settled) {
      const cd den = y.dot(B * x);
      out.omega = std::abs(den) > 0 ? y.dot(A * x) / den : lambda;
      out.right = x;
      out.left = y;
      return std::isfinite(std::abs(out.omega));
    }
  }
  return false;
}

}  // namespace nc
