#include "neutral/stability/long_wave.hpp"
#include "neutral/stability/dense_lu.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>

namespace nc {

namespace {
constexpr int kMaxNull = 4;
// A bordered matrix whose pivot ratio (min |U_ii| / max |U_ii| of its LU) is below this is
// singular. Measured for the granular symmetric pencils at N = 64 and 96: too few borders for
// the null space, 4e-18 to 5e-16 (exactly singular, round-off); the right number, 4e-8 to
// 2e-5.
constexpr double kSingular = 1e-12;
constexpr double kNullResidual = 1e-8;
// The smallest singular value of T (scaled, see make_setup) below which the zero eigenvalue is
// taken for a Jordan block: T = 0 exactly there. Measured 0.0xx-1 for the pencils tested.
constexpr double kNotSemisimple = 1e-10;

double inf_norm(const Eigen::MatrixXcd& A) { return A.rowwise().lpNorm<1>().maxCoeff(); }

// [[A, s col], [s row^H, 0]]; s brings the borders to the size of A's rows (L0 carries the N^4
// of a second Chebyshev derivative; O(1) borders would be lost in the pivoting).
Eigen::MatrixXcd bordered(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& col, const Eigen::MatrixXcd& row, double s) {
  const int m = static_cast<int>(A.rows()), r = static_cast<int>(col.cols());
  Eigen::MatrixXcd M = Eigen::MatrixXcd::Zero(m + r, m + r);
  M.topLeftCorner(m, m) = A;
  M.topRightCorner(m, r) = s * col;
  M.bottomLeftCorner(r, m) = s * row.adjoint();
  return M;
}

// Fixed vectors with no special structure (no symmetry, no zero entries), r columns.
Eigen::MatrixXcd generic_vectors(int m, int r) {
  Eigen::MatrixXcd V(m, r);
  for (int j = 0; j < r; ++j)
    for (int i = 0; i < m; ++i)
      V(i, j) = cd(1.0 + 0.5 * std::sin((1.7 + 0.61 * j) * i + 0.3 + j), 0.25 * std::cos((0.9 + 0.37 * j) * i + 1.1 * (j + 1)));
  return V;
}

// min |U_ii| / max |U_ii| of an LU with partial pivoting: an O(m) indicator of singularity
// (LAPACK-style rcond estimates cost several solves, 4 ms at m = 131, more than the LU).
template <class LU>
double pivot_ratio(const LU& lu) {
  const Eigen::VectorXd d = lu.matrixLU().diagonal().cwiseAbs();
  return d.minCoeff() / d.maxCoeff();
}

bool debug() {
  static const bool on = std::getenv("NEUTRAL_LONG_WAVE_DEBUG") != nullptr;
  return on;
}

// Everything the branches share: the null basis Q, the LU of the null-space bordered matrix
// M = [[L0, s B V], [s V^H, 0]] (which also serves every order, see solve), the order-1
// solves X, Y and the eigen-decomposition Y = C diag(lambda) C^-1.
struct Setup {
  int m = 0, r = 0;
  Eigen::MatrixXcd B, Q, Z, Tinv, X, Y, C, Cinv;
  // Kept for the derivative (SetupDerivative): the borders V, M^-1 [0; I] (the null basis
  // before orthonormalisation, Q = Phi Rinv), M^-1 [B Q; 0] and M^-1 [-L1 Q; 0].
  Eigen::MatrixXcd V, PhiG, Rinv, ZT, sol1;
  bool border_moves = true;  // the border column is B V (false: V itself, where B V = 0)
  Eigen::VectorXcd lambda;
  DenseLU lu;
  double s = 1, null_residual = 0, pivot_null = 0, semisimple = 0;

  // L0 x - B Q y = rhs (columns) with V^H x = 0, by the one LU of M: M [x~; y~] = [rhs; 0] gives
  // L0 x~ + s B V y~ = rhs, and with M [Z; T] = [B Q; 0] (L0 Z + s B V T = B Q),
  // y = -T^-1 y~, x = x~ + Z y satisfy L0 x - B Q y = rhs - s B V (y~ + T y) = rhs. T is
  // regular exactly where the bordered matrix [[L0, -B Q], [Q^H, 0]] of the expansion is.
  std::pair<Eigen::MatrixXcd, Eigen::MatrixXcd> solve(const Eigen::MatrixXcd& rhs, Eigen::MatrixXcd* sol_out = nullptr) const {
    const Eigen::MatrixXcd sol = solve_m(rhs);
    const Eigen::MatrixXcd y = -Tinv * sol.bottomRows(r);
    if (sol_out) *sol_out = sol;
    return {sol.topRows(m) + Z * y, y};
  }
  // M^-1 [rhs; 0].
  Eigen::MatrixXcd solve_m(const Eigen::MatrixXcd& rhs) const {
    Eigen::MatrixXcd full = Eigen::MatrixXcd::Zero(m + r, rhs.cols());
    full.topRows(m) = rhs;
    return lu.solve(full);
  }
};

// The derivative of everything in Setup along a pencil direction dP (P + s dP, d/ds at 0),
// forward mode with the same LU: M(s) = [[L0 + s dL0, s_b (B + s dB) V], [s_b V^H, 0]] (the
// border scale s_b and V fixed), so M^-1(s) w(s) has derivative M^-1 (w' - M' M^-1 w). The
// null basis is differentiated as Q(s) = Phi(s) Rinv (not re-orthonormalised: any smooth
// basis of null(L0(s)) gives the same w), the eigenvectors of Y with the usual first-order
// perturbation (distinct eigenvalues, which make_setup's callers already require).
struct SetupDerivative {
  Eigen::MatrixXcd dQ, dZ, dTinv, dX, dY, dC, dCinv;
  Eigen::VectorXcd dlambda;
};

// M' [top; bottom] for the direction dP (top rows only; M's bottom rows do not move).
Eigen::MatrixXcd moved_rows(const Setup& S, const Pencil& dP, const Eigen::MatrixXcd& sol) {
  if (!S.border_moves) return dP.L0 * sol.topRows(S.m);
  const Eigen::MatrixXcd dBV = dP.B.cast<cd>() * S.V;
  return dP.L0 * sol.topRows(S.m) + S.s * (dBV * sol.bottomRows(S.r));
}

// d/ds of S.solve(rhs) given its M^-1 [rhs; 0] (sol) and d rhs/ds.
std::pair<Eigen::MatrixXcd, Eigen::MatrixXcd> solve_derivative(const Setup& S, const SetupDerivative& D, const Pencil& dP,
                                                               const Eigen::MatrixXcd& sol, const Eigen::MatrixXcd& drhs) {
  const Eigen::MatrixXcd dsol = S.solve_m(drhs - moved_rows(S, dP, sol));
  const Eigen::MatrixXcd y = -S.Tinv * sol.bottomRows(S.r);
  const Eigen::MatrixXcd dy = -D.dTinv * sol.bottomRows(S.r) - S.Tinv * dsol.bottomRows(S.r);
  return {dsol.topRows(S.m) + D.dZ * y + S.Z * dy, dy};
}

SetupDerivative setup_derivative(const Setup& S, const Pencil& P, const Pencil& dP) {
  SetupDerivative D;
  const int m = S.m, r = S.r;
  D.dQ = -S.solve_m(moved_rows(S, dP, S.PhiG)).topRows(m) * S.Rinv;
  const Eigen::MatrixXcd dBQ = dP.B.cast<cd>() * S.Q + S.B * D.dQ;
  const Eigen::MatrixXcd dZT = S.solve_m(dBQ - moved_rows(S, dP, S.ZT));
  D.dZ = dZT.topRows(m);
  D.dTinv = -S.Tinv * dZT.bottomRows(r) * S.Tinv;
  std::tie(D.dX, D.dY) = solve_derivative(S, D, dP, S.sol1, -(dP.L1 * S.Q + P.L1 * D.dQ));
  D.dlambda.resize(r);
  D.dC = Eigen::MatrixXcd::Zero(r, r);
  for (int j = 0; j < r; ++j) {
    D.dlambda(j) = (S.Cinv.row(j) * D.dY * S.C.col(j))(0);
    for (int i = 0; i < r; ++i)
      if (i != j) D.dC.col(j) += S.C.col(i) * ((S.Cinv.row(i) * D.dY * S.C.col(j))(0) / (S.lambda(j) - S.lambda(i)));
  }
  D.dCinv = -S.Cinv * D.dC * S.Cinv;
  return D;
}

Setup make_setup(const Pencil& P, int null_dimension) {
  Setup S;
  S.m = P.size();
  const int m = S.m;
  S.B = P.B.cast<cd>();
  const double scale = inf_norm(P.L0);
  if (!(scale > 0)) throw std::runtime_error("long_wave_expansion: L0 is zero");

  // Null space: M [Phi; G] = [0; I], with as many borders as null vectors (fewer or more leave M
  // singular): from null_dimension if given, else from 1 up.
  Eigen::MatrixXcd BV, V;
  const int r0 = null_dimension > 0 ? null_dimension : 1, r1 = null_dimension > 0 ? null_dimension : kMaxNull;
  for (int r = r0; r <= r1 && S.r == 0; ++r) {
    V = generic_vectors(m, r);
    BV = S.B * V;
    if (BV.lpNorm<Eigen::Infinity>() == 0) BV = V;
    S.s = scale / BV.lpNorm<Eigen::Infinity>();
    S.lu.compute(bordered(P.L0, BV, V, S.s));
    const double rc = pivot_ratio(S.lu);
    if (debug()) std::fprintf(stderr, "long_wave: m %d, %d border(s): pivot ratio %.3e\n", m, r, rc);
    if (!(rc > kSingular)) continue;
    S.r = r;
    S.pivot_null = rc;
  }
  if (S.r == 0) {
    if (null_dimension > 0)
      throw std::runtime_error("long_wave_expansion: L0 does not have " + std::to_string(null_dimension) + " null vectors");
    throw std::runtime_error("long_wave_expansion: L0 has more than " + std::to_string(kMaxNull) + " null vectors");
  }
  const int r = S.r;
  S.V = V;
  S.border_moves = (S.B * V).lpNorm<Eigen::Infinity>() != 0;
  Eigen::MatrixXcd rhs = Eigen::MatrixXcd::Zero(m + r, r);
  rhs.bottomRows(r).setIdentity();
  S.PhiG = S.lu.solve(rhs);
  const Eigen::MatrixXcd Phi = S.PhiG.topRows(m);
  const Eigen::HouseholderQR<Eigen::MatrixXcd> qr(Phi);
  S.Q = qr.householderQ() * Eigen::MatrixXcd::Identity(m, r);
  S.Rinv = (S.Q.adjoint() * Phi).inverse();
  S.null_residual = (P.L0 * S.Q).lpNorm<Eigen::Infinity>() / (scale * S.Q.lpNorm<Eigen::Infinity>());
  if (!(S.null_residual < kNullResidual))
    throw std::runtime_error("long_wave_expansion: L0 has no null vector (relative residual " +
                             std::to_string(S.null_residual) + "): no mode with Omega = 0 at K = 0");

  // Z, T for the expansion's solves; T scaled to O(1) (s B V T is B Q up to range(L0)).
  const Eigen::MatrixXcd BQ = S.B * S.Q;
  if (BQ.lpNorm<Eigen::Infinity>() == 0) throw std::runtime_error("long_wave_expansion: B Q = 0 (infinite eigenvalues)");
  rhs.setZero();
  rhs.topRows(m) = BQ;
  S.ZT = S.lu.solve(rhs);
  S.Z = S.ZT.topRows(m);
  const Eigen::MatrixXcd T = S.ZT.bottomRows(r);
  const double t_scale = S.s * BV.lpNorm<Eigen::Infinity>() / BQ.lpNorm<Eigen::Infinity>();
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(T * t_scale);
  S.semisimple = svd.singularValues()(r - 1);
  if (debug()) std::fprintf(stderr, "long_wave: null dimension %d, residual %.3e, semisimple %.3e\n", r, S.null_residual, S.semisimple);
  if (!(S.semisimple > kNotSemisimple))
    throw std::runtime_error("long_wave_expansion: P^H B Q is singular (" + std::to_string(S.semisimple) +
                             "): Omega = 0 is not a semisimple eigenvalue at K = 0 (a Jordan block)");
  S.Tinv = T.inverse();

  // Order 1 for every null direction: L0 X - B Q Y = -L1 Q.
  std::tie(S.X, S.Y) = S.solve(-(P.L1 * S.Q), &S.sol1);
  if (r == 1) {
    S.lambda = S.Y.col(0);
    S.C = Eigen::MatrixXcd::Identity(1, 1);
    S.Cinv = S.C;
  } else {
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(S.Y);
    S.lambda = es.eigenvalues();
    S.C = es.eigenvectors();
    S.Cinv = S.C.inverse();
  }
  return S;
}

// The branch's derivative along a pencil direction, when asked for: dP, its SetupDerivative
// and dw (filled with dw_k/ds, k = 0..order).
struct BranchDerivative {
  const Pencil& dP;
  const SetupDerivative& D;
  std::vector<cd>& dw;
};

// The recursion of the header, and with d its forward-mode derivative step by step (each
// order's bordered solve differentiated by solve_derivative: the same LU). The w do not
// depend on how q0 and the qk are normalised, so the derivative may keep c0's normalisation
// factor fixed.
LongWaveExpansion expand_branch(const Setup& S, const Pencil& P, int b, int order, const BranchDerivative* d = nullptr) {
  const int m = S.m, r = S.r;
  LongWaveExpansion e;
  e.null_dimension = r;
  e.branch = b;
  e.null_residual = S.null_residual;
  e.pivot_null = S.pivot_null;
  e.semisimple = S.semisimple;
  for (int j = 0; j < r; ++j) e.w1_branches.push_back(S.lambda(j));
  const cd lb = S.lambda(b);
  double scale_l = 0;
  for (int j = 0; j < r; ++j) scale_l = std::max(scale_l, std::abs(S.lambda(j)));
  for (int j = 0; j < r; ++j)
    if (j != b && !(std::abs(S.lambda(j) - lb) > 1e-8 * scale_l))
      throw std::runtime_error("long_wave_expansion: two branches of Omega = 0 have the same w1; they do not split at first order");

  // q0 = Q c0 with unit norm (Q orthonormal, |c0| = 1) and its largest component real positive.
  Eigen::VectorXcd c0 = S.C.col(b) / S.C.col(b).norm();
  Eigen::VectorXcd q0 = S.Q * c0;
  Eigen::Index imax;
  q0.cwiseAbs().maxCoeff(&imax);
  const cd phase = std::conj(q0(imax)) / std::abs(q0(imax));
  c0 *= phase;
  q0 *= phase;
  e.q.push_back(q0);
  e.w.assign(order + 1, cd(0));
  e.w[1] = lb;
  e.q.push_back(S.X * c0);  // q1 up to its null-space component, fixed at order 2

  // Derivatives: dc0, dq[k], dw[k] (unused without d).
  Eigen::VectorXcd dc0;
  std::vector<Eigen::VectorXcd> dq;
  if (d) {
    const SetupDerivative& D = d->D;
    dc0 = D.dC.col(b) * (phase / S.C.col(b).norm());
    dq.push_back(D.dQ * c0 + S.Q * dc0);
    dq.push_back(D.dX * c0 + S.X * dc0);
    d->dw.assign(order + 1, cd(0));
    d->dw[1] = D.dlambda(b);
  }

  for (int k = 2; k <= order; ++k) {
    Eigen::VectorXcd rhs_k = -(P.L1 * e.q[k - 1]) - P.L2 * e.q[k - 2];
    for (int j = 1; j <= k - 1; ++j) rhs_k += e.w[j] * (S.B * e.q[k - j]);
    Eigen::MatrixXcd sol;
    const auto [x, yy] = S.solve(rhs_k, d ? &sol : nullptr);
    const Eigen::VectorXcd y = yy.col(0);
    Eigen::VectorXcd qk = x.col(0);
    Eigen::VectorXcd dqk, dy;
    if (d) {
      const Pencil& dP = d->dP;
      const Eigen::MatrixXd& dB = dP.B;
      Eigen::VectorXcd drhs = -(dP.L1 * e.q[k - 1] + P.L1 * dq[k - 1]) - (dP.L2 * e.q[k - 2] + P.L2 * dq[k - 2]);
      for (int j = 1; j <= k - 1; ++j)
        drhs += d->dw[j] * (S.B * e.q[k - j]) + e.w[j] * (dB.cast<cd>() * e.q[k - j] + S.B * dq[k - j]);
      const auto [dx, ddy] = solve_derivative(S, d->D, dP, sol, drhs);
      dqk = dx.col(0);
      dy = ddy.col(0);
    }
    if (r == 1) {
      e.w[k] = y(0) / c0(0);
      if (d) d->dw[k] = (dy(0) - e.w[k] * dc0(0)) / c0(0);
    } else {
      // y in the eigenvectors of Y: its component along c0 is wk; the others are removed by the
      // null-space component beta_j c_j of q_{k-1}, which adds (lambda_j - lambda_b) beta_j c_j
      // to y and X c_j beta_j to qk.
      const Eigen::VectorXcd eta = S.Cinv * y;
      const cd den = (S.Cinv.row(b) * c0)(0);
      e.w[k] = eta(b) / den;
      Eigen::VectorXcd gamma = Eigen::VectorXcd::Zero(r);
      for (int j = 0; j < r; ++j)
        if (j != b) gamma += (-eta(j) / (S.lambda(j) - lb)) * S.C.col(j);
      if (d) {
        const SetupDerivative& D = d->D;
        const Eigen::VectorXcd deta = D.dCinv * y + S.Cinv * dy;
        const cd dden = (D.dCinv.row(b) * c0)(0) + (S.Cinv.row(b) * dc0)(0);
        d->dw[k] = (deta(b) - e.w[k] * dden) / den;
        Eigen::VectorXcd dgamma = Eigen::VectorXcd::Zero(r);
        for (int j = 0; j < r; ++j) {
          if (j == b) continue;
          const cd gap = S.lambda(j) - lb, dgap = D.dlambda(j) - D.dlambda(b);
          dgamma += (-deta(j) / gap + eta(j) * dgap / (gap * gap)) * S.C.col(j) + (-eta(j) / gap) * D.dC.col(j);
        }
        dq[k - 1] += D.dQ * gamma + S.Q * dgamma;
        dqk += D.dX * gamma + S.X * dgamma;
      }
      e.q[k - 1] += S.Q * gamma;
      qk += S.X * gamma;
    }
    e.q.push_back(std::move(qk));
    if (d) dq.push_back(std::move(dqk));
  }
  (void)m;

  auto coef = [&](int k) { return k <= order ? e.w[k] : cd(NAN, NAN); };
  e.c1 = -coef(1).imag();
  e.a2 = coef(2).real();
  e.c3 = -coef(3).imag();
  e.a4 = coef(4).real();
  for (int k = 1; k <= order; ++k) {
    const double a = std::abs(e.w[k]);
    if (a == 0) continue;
    const double off = (k % 2 == 1) ? std::abs(e.w[k].real()) : std::abs(e.w[k].imag());
    e.parity_defect = std::max(e.parity_defect, off / a);
  }
  return e;
}
}  // namespace

struct LongWaveSeries::Impl {
  Pencil P;
  Setup S;
  int branch = 0, order = 0;
};

LongWaveSeries::LongWaveSeries(const Pencil& P, int order, const Eigen::VectorXcd* q0_guess, int null_dimension,
                               LongWaveBranch choice) {
  if (order < 1) throw std::invalid_argument("long_wave_expansion: order must be at least 1");
  if (q0_guess && q0_guess->size() != P.size()) throw std::invalid_argument("long_wave_expansion: q0_guess has the wrong size");
  auto impl = std::make_shared<Impl>();
  impl->S = make_setup(P, null_dimension);
  const Setup& S = impl->S;
  int best = 0;
  double overlap = 1;
  const bool neutral = choice == LongWaveBranch::Neutral && S.r > 1;
  if (neutral) {
    double smallest = HUGE_VAL;
    for (int j = 0; j < S.r; ++j) {
      LongWaveExpansion e = expand_branch(S, P, j, order);
      if (std::abs(e.a2) < smallest) smallest = std::abs(e.a2), best = j, e_ = std::move(e);
    }
    if (q0_guess) overlap = std::abs(q0_guess->dot(e_.q[0])) / (q0_guess->norm() * e_.q[0].norm());
  } else if (q0_guess) {
    overlap = -1;
    const double gn = q0_guess->norm();
    for (int j = 0; j < S.r; ++j) {
      const Eigen::VectorXcd qj = S.Q * S.C.col(j);
      const double o = std::abs(q0_guess->dot(qj)) / (gn * qj.norm());
      if (o > overlap) overlap = o, best = j;
    }
  } else if (S.r > 1) {
    std::string w1s;
    for (int j = 0; j < S.r; ++j) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s(%.6g%+.6gi)", j ? ", " : "", S.lambda(j).real(), S.lambda(j).imag());
      w1s += buf;
    }
    throw std::runtime_error("long_wave_expansion: L0 has " + std::to_string(S.r) + " null vectors (w1 = " + w1s +
                             "); pass q0_guess to choose the branch");
  }
  if (!neutral) e_ = expand_branch(S, P, best, order);
  e_.overlap = overlap;
  impl->P = P;
  impl->branch = best;
  impl->order = order;
  impl_ = std::move(impl);
}

std::vector<cd> LongWaveSeries::derivative(const Pencil& dP, int order) const {
  if (dP.size() != impl_->P.size()) throw std::invalid_argument("LongWaveSeries::derivative: dP has the wrong size");
  order = order < 1 ? impl_->order : std::min(order, impl_->order);
  const SetupDerivative D = setup_derivative(impl_->S, impl_->P, dP);
  std::vector<cd> dw;
  const BranchDerivative d{dP, D, dw};
  expand_branch(impl_->S, impl_->P, impl_->branch, order, &d);
  return dw;
}

LongWaveExpansion long_wave_expansion(const Pencil& P, int order, const Eigen::VectorXcd* q0_guess, int null_dimension,
                                      LongWaveBranch choice) {
  return LongWaveSeries(P, order, q0_guess, null_dimension, choice).expansion();
}

std::vector<LongWaveExpansion> long_wave_branches(const Pencil& P, int order, int null_dimension) {
  if (order < 1) throw std::invalid_argument("long_wave_branches: order must be at least 1");
  const Setup S = make_setup(P, null_dimension);
  std::vector<LongWaveExpansion> out;
  for (int j = 0; j < S.r; ++j) out.push_back(expand_branch(S, P, j, order));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return std::abs(a.w[1]) < std::abs(b.w[1]); });
  return out;
}

cd long_wave_omega(const LongWaveExpansion& e, double K) {
  cd sum = 0;
  for (int k = static_cast<int>(e.w.size()) - 1; k >= 1; --k) sum = (sum + e.w[k]) * K;
  return sum;
}

double long_wave_growth(const LongWaveExpansion& e, double K) { return long_wave_omega(e, K).real(); }

}  // namespace nc
