#include "neutral/stability/spectrum.hpp"
#include "neutral/core/work_counters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

// LAPACK through LAPACKE (Eigen's declarations, EIGEN_USE_LAPACKE_STRICT): it passes the
// Fortran character lengths as the library was built to take them.
namespace {
lapack_complex_double* lc(std::complex<double>* z) { return reinterpret_cast<lapack_complex_double*>(z); }
}  // namespace

namespace nc {
namespace {

void sort_by_growth(std::vector<Eigenpair>& v) {
  std::sort(v.begin(), v.end(), [](const Eigenpair& a, const Eigenpair& b) { return a.omega.real() > b.omega.real(); });
}

// The finite eigenvalues of (A, B) for a diagonal B whose zero entries are algebraic rows
// (wall conditions): those unknowns z eliminated through their own rows (A_zz x_z = -A_zd x_d),
// the rest is the standard problem B_dd^-1 (A_dd - A_dz A_zz^-1 A_zd) x_d = Omega x_d, of the
// same finite eigenvalues, by zgeev: about half the cost of zggev on the whole pencil (figure
// 6's class pencils, N = 48 and 64, 80 spectra each: 0.77 -> 0.42 s and 1.56 -> 0.77 s CPU), but
// less accurate: the top five eigenvalues 3e-9 relative from QZ's (which moved Brent's maximum
// of a flat growth by 1e-6 in K): for screening only. False (nothing done) where B is not of
// that form, or A_zz or B_dd is too ill-conditioned to eliminate through: QZ then.
bool reduced_eigenvalues(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B, std::vector<Eigenpair>& out) {
  using cd = std::complex<double>;
  const int n = static_cast<int>(A.rows());
  std::vector<int> d, z;
  double bmax = 0, bmin = HUGE_VAL;
  for (int i = 0; i < n; ++i) {
    const double b = std::abs(B(i, i));
    if (b > 0) {
      d.push_back(i);
      bmax = std::max(bmax, b), bmin = std::min(bmin, b);
    } else {
      z.push_back(i);
    }
  }
  if (d.empty() || z.empty() || bmin < 1e-8 * bmax) return false;
  if (!(B - Eigen::MatrixXcd(B.diagonal().asDiagonal())).isZero(0)) return false;
  const int nd = static_cast<int>(d.size()), nz = static_cast<int>(z.size());
  Eigen::MatrixXcd Add(nd, nd), Adz(nd, nz), Azd(nz, nd), Azz(nz, nz);
  for (int i = 0; i < nd; ++i) {
    for (int j = 0; j < nd; ++j) Add(i, j) = A(d[i], d[j]);
    for (int j = 0; j < nz; ++j) Adz(i, j) = A(d[i], z[j]);
  }
  for (int i = 0; i < nz; ++i) {
    for (int j = 0; j < nd; ++j) Azd(i, j) = A(z[i], d[j]);
    for (int j = 0; j < nz; ++j) Azz(i, j) = A(z[i], z[j]);
  }
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(Azz);
  if (!(lu.rcond() > 1e-10)) return false;
  Eigen::MatrixXcd M = Add - Adz * lu.solve(Azd);
  for (int i = 0; i < nd; ++i) M.row(i) /= B(d[i], d[i]);
  int info = 0, lwork = -1, one = 1;
  Eigen::VectorXcd w(nd);
  cd wq, none;
  Eigen::VectorXd rwork(2 * nd);
  info = LAPACKE_zgeev_work(LAPACK_COL_MAJOR, 'N', 'N', nd, lc(M.data()), nd, lc(w.data()), lc(&none), one, lc(&none), one, lc(&wq),
                            lwork, rwork.data());
  lwork = static_cast<int>(wq.real());
  Eigen::VectorXcd work(lwork);
  info = LAPACKE_zgeev_work(LAPACK_COL_MAJOR, 'N', 'N', nd, lc(M.data()), nd, lc(w.data()), lc(&none), one, lc(&none), one,
                            lc(work.data()), lwork, rwork.data());
  if (info != 0) return false;
  out.clear();
  for (int k = 0; k < nd; ++k) {
    // The same cut as zggev's |alpha / beta| > 1e8 below: no rate of these problems is near it.
    if (!(std::abs(w(k)) <= 1e8)) continue;
    Eigenpair e;
    e.omega = w(k);
    out.push_back(std::move(e));
  }
  return true;
}

}  // namespace

std::vector<Eigenpair> screening_eigenvalues(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B) {
  std::vector<Eigenpair> out;
  if (!reduced_eigenvalues(A, B, out)) return generalized_eigen(A, B, false, false);
  ++work_counters().dense_spectra;
  sort_by_growth(out);
  return out;
}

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
  info = LAPACKE_zggev_work(LAPACK_COL_MAJOR, jl, jr, n, lc(A.data()), n, lc(B.data()), n, lc(alpha.data()), lc(beta.data()),
                            lc(VL.data()), ldvl, lc(VR.data()), ldvr, lc(&wq), lwork, rwork.data());
  lwork = static_cast<int>(wq.real());
  Eigen::VectorXcd work(lwork);
  info = LAPACKE_zggev_work(LAPACK_COL_MAJOR, jl, jr, n, lc(A.data()), n, lc(B.data()), n, lc(alpha.data()), lc(beta.data()),
                            lc(VL.data()), ldvl, lc(VR.data()), ldvr, lc(work.data()), lwork, rwork.data());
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
  sort_by_growth(out);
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
