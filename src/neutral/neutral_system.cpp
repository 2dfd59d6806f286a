#include "neutral/neutral/neutral_system.hpp"
#include "neutral/stability/adjoint_solve.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace nc {

NeutralSystem::NeutralSystem(const PdeProblem& problem, const Grid& grid, std::vector<double> p, int mu_index, Symmetry s)
    : NeutralSystem(std::make_shared<PencilCache>(problem, grid), std::move(p), mu_index, s) {}

NeutralSystem::NeutralSystem(std::shared_ptr<PencilCache> cache, std::vector<double> p, int mu_index, Symmetry s)
    : cache_(std::move(cache)), problem_(cache_->problem()), p_(std::move(p)), mu_(mu_index), s_(s) {}

void NeutralSystem::set_parameter(int index, double value) { p_[index] = value; }

void NeutralSystem::set_borders(const Eigen::VectorXcd& right, const Eigen::VectorXcd& left) {
  c_ = right / right.squaredNorm();
  b_ = left / left.norm();
}

std::vector<double> NeutralSystem::parameters_at(double mu) const {
  std::vector<double> p = p_;
  p[mu_] = mu;
  return p;
}

const Pencil& NeutralSystem::pencil_at(double mu) { return cache_->class_pencil(parameters_at(mu), s_).pencil; }

namespace {
// LOCA asks for F, then for the Jacobian and for dF/dp at the same x, each of which starts from
// the evaluation there (a bordered LU). An evaluation is a function of the class pencil, z and
// the borders only, and the pencil of its base state (x, p), class, problem and grid: the last
// one per thread is kept, keyed by all of these by value (the pencil's address alone could be
// reused after an eviction), so a hit returns exactly what a new evaluation would.
struct EvaluationMemo {
  const PdeProblem* problem = nullptr;
  const ClassPencil* pencil = nullptr;
  Symmetry s = Symmetry::Symmetric;
  Method method = Method::Chebyshev;
  int fd_order = 0;
  Eigen::VectorXd y, x;
  std::vector<double> p;
  Eigen::Vector3d z;
  Eigen::VectorXcd b, c;
  NeutralEvaluation e;
  bool valid = false;
};
thread_local EvaluationMemo memo;

template <class V> bool same(const V& a, const V& b) { return a.size() == b.size() && a == b; }
}  // namespace

NeutralEvaluation NeutralSystem::evaluate(const Eigen::Vector3d& z) {
  const std::vector<double> p = parameters_at(z(2));
  const BaseState& state = cache_->at(p).state;
  const ClassPencil& P = cache_->class_pencil(p, s_);
  const Grid& g = cache_->system().grid();
  EvaluationMemo& m = memo;
  if (m.valid && m.problem == &problem_ && m.pencil == &P && m.s == s_ && m.method == g.method && m.fd_order == g.fd_order &&
      same(m.y, g.y) && same(m.x, state.x) && m.p == state.p && m.z == z && same(m.b, b_) && same(m.c, c_))
    return m.e;
  m.valid = false;
  m.e = evaluate_at(P.pencil, z(0), z(1));
  m.problem = &problem_, m.pencil = &P, m.s = s_, m.method = g.method, m.fd_order = g.fd_order;
  m.y = g.y, m.x = state.x, m.p = state.p, m.z = z, m.b = b_, m.c = c_;
  m.valid = true;
  return m.e;
}

NeutralEvaluation NeutralSystem::evaluate_at(const Pencil& P, double omega, double K) const {
  BorderedSolve b = bordered_solve(P, cd(0, omega), K, b_, c_);
  NeutralEvaluation e;
  e.phi = b.phi;
  e.psi = b.psi;
  e.g = b.g;
  e.omega_K = b.omega_K;
  e.psi_B_phi = b.psi_B_phi;
  e.lu = std::make_shared<DenseLU>(std::move(b.lu));
  e.F << e.g.real(), e.g.imag(), e.omega_K.real();
  return e;
}

Eigen::Vector3d NeutralSystem::parameter_column_by_moved_lu(const Eigen::Vector3d& z, const NeutralEvaluation& at, int k) {
  // One-sided along the tangent from the evaluation `at`: h = 1e-7 relative keeps truncation
  // (1e-7 relative) and round-off (1e-9) below what Newton and LOCA's predictor notice.
  const std::vector<double> p = parameters_at(z(2));
  const double h = 1e-7 * std::max(1.0, std::abs(p[k]));
  const ClassPencil moved = cache_->moved_class_pencil(p, s_, k, h);
  return (evaluate_at(moved.pencil, z(0), z(1)).F - at.F) / h;
}

namespace {
// Rows 0-1, columns 0-1 of the Jacobian: g_omega = -psi^H (-i B) phi, g_K = -psi^H L_K phi.
void g_columns(const Pencil& P, double K, const NeutralEvaluation& at, Eigen::Matrix3d& J) {
  const cd g_omega = -at.psi.dot(cd(0, -1) * (P.B * at.phi));
  const cd g_K = -at.psi.dot(P.dL(K) * at.phi);
  J(0, 0) = g_omega.real();
  J(1, 0) = g_omega.imag();
  J(0, 1) = g_K.real();
  J(1, 1) = g_K.imag();
}

// The derivative of (g, Omega_K) along a change s of the pencil or of the point's Omega or K,
// given M_s phi, M_s^H psi, (L_K)_s phi and B_s phi (either of the last two may be absent):
// phi_s = -A^-1 [M_s phi; 0] and psi_s = -A^-H [M_s^H psi; 0] by back-substitution with the
// evaluation's LU (see the header), so that no further LU is needed.
struct ChangeResult {
  cd g, omega_K;
};
class Substitution {
 public:
  Substitution(const Pencil& P, double K, const NeutralEvaluation& at)
      : P_(P), at_(at), LK_(P.dL(K)), LK_phi_(LK_ * at.phi), B_phi_(P.B * at.phi) {
    if (!at.lu) throw std::logic_error("NeutralSystem: the evaluation carries no LU");
  }
  const Eigen::MatrixXcd& LK() const { return LK_; }
  const Eigen::VectorXcd& LK_phi() const { return LK_phi_; }
  const Eigen::VectorXcd& B_phi() const { return B_phi_; }
  ChangeResult along(const Eigen::VectorXcd& Ms_phi, const Eigen::VectorXcd& MsH_psi, const Eigen::VectorXcd* LKs_phi,
                     const Eigen::VectorXcd* Bs_phi) const {
    const int m = P_.size();
    Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(m + 1);
    rhs.head(m) = Ms_phi;
    const Eigen::VectorXcd x_s = at_.lu->solve(rhs);
    rhs.head(m) = MsH_psi;
    const Eigen::VectorXcd y_s = adjoint_solve(*at_.lu, rhs);
    const Eigen::VectorXcd phi_s = -x_s.head(m), psi_s = -y_s.head(m);
    ChangeResult r;
    r.g = -at_.psi.dot(Ms_phi);
    cd dN = psi_s.dot(LK_phi_) + at_.psi.dot(LK_ * phi_s);
    if (LKs_phi) dN += at_.psi.dot(*LKs_phi);
    cd dD = psi_s.dot(B_phi_) + at_.psi.dot(P_.B * phi_s);
    if (Bs_phi) dD += at_.psi.dot(*Bs_phi);
    r.omega_K = (dN - at_.omega_K * dD) / at_.psi_B_phi;
    return r;
  }

 private:
  const Pencil& P_;
  const NeutralEvaluation& at_;
  Eigen::MatrixXcd LK_;
  Eigen::VectorXcd LK_phi_, B_phi_;
};

// Row 2, columns 0-1, exact (M_omega = -i B, M_K = L_K, (L_K)_K = 2 L2), instead of an LU
// per difference.
void exact_third_row(const Pencil& P, const NeutralEvaluation& at, const Substitution& sub, Eigen::Matrix3d& J) {
  const cd i_unit(0, 1);
  const Eigen::VectorXcd LKH_psi = sub.LK().adjoint() * at.psi, BH_psi = P.B.transpose() * at.psi;
  J(2, 0) = sub.along(-i_unit * sub.B_phi(), i_unit * BH_psi, nullptr, nullptr).omega_K.real();
  const Eigen::VectorXcd L2_phi = 2.0 * (P.L2 * at.phi);
  J(2, 1) = sub.along(sub.LK_phi(), LKH_psi, &L2_phi, nullptr).omega_K.real();
}

// (L(K) - Omega B) v, (L(K) - Omega B)^H w, L_K v and B v by products with the pencil's own
// matrices: no matrix of size m^2 is formed (each would be a fresh allocation).
struct PencilProducts {
  Eigen::VectorXcd M_v, MH_w, LK_v, B_v;
  PencilProducts(const Pencil& P, double K, cd Omega, const Eigen::VectorXcd& v, const Eigen::VectorXcd& w) {
    const Eigen::VectorXcd L1_v = P.L1 * v, L2_v = P.L2 * v;
    B_v = P.B * v;
    M_v = P.L0 * v + K * L1_v + (K * K) * L2_v - Omega * B_v;
    MH_w = P.L0.adjoint() * w + K * (P.L1.adjoint() * w) + (K * K) * (P.L2.adjoint() * w) -
           std::conj(Omega) * (P.B.transpose() * w);
    LK_v = L1_v + (2.0 * K) * L2_v;
  }
};

// The pencil's change along the tangent, one-sided with parameter_column's h (p: the
// parameters at z); F's derivative along it by back-substitution with `at`'s LU (in sub)
// instead of the moved pencil's own LU.
Eigen::Vector3d substituted_column(PencilCache& cache, const std::vector<double>& p, Symmetry s, const Pencil& P,
                                   const Eigen::Vector3d& z, const NeutralEvaluation& at, int k, const Substitution& sub) {
  const double h = 1e-7 * std::max(1.0, std::abs(p[k])), K = z(1);
  const ClassPencil moved = cache.moved_class_pencil(p, s, k, h);
  const cd Omega(0, z(0));
  const PencilProducts a(moved.pencil, K, Omega, at.phi, at.psi), b(P, K, Omega, at.phi, at.psi);
  const Eigen::VectorXcd LKs_phi = (a.LK_v - b.LK_v) / h, Bs_phi = (a.B_v - b.B_v) / h;
  const ChangeResult r = sub.along((a.M_v - b.M_v) / h, (a.MH_w - b.MH_w) / h, &LKs_phi, &Bs_phi);
  return Eigen::Vector3d(r.g.real(), r.g.imag(), r.omega_K.real());
}
}  // namespace

Eigen::Vector3d NeutralSystem::parameter_column(const Eigen::Vector3d& z, const NeutralEvaluation& at, int k) {
  const Pencil& P = pencil_at(z(2));
  return substituted_column(*cache_, parameters_at(z(2)), s_, P, z, at, k, Substitution(P, z(1), at));
}

Eigen::Matrix3d NeutralSystem::jacobian(const Eigen::Vector3d& z, const NeutralEvaluation& at) {
  // Every column by back-substitution with the evaluation's LU: the omega and K columns
  // exact, the parameter column along the base tangent (no LU besides the evaluation's; the
  // third row by central differences cost four LUs and the parameter column one).
  const Pencil& P = pencil_at(z(2));
  const Substitution sub(P, z(1), at);
  Eigen::Matrix3d J;
  g_columns(P, z(1), at, J);
  exact_third_row(P, at, sub, J);
  J.col(2) = substituted_column(*cache_, parameters_at(z(2)), s_, P, z, at, mu_, sub);
  return J;
}

NeutralPoint NeutralSystem::solve(Eigen::Vector3d z, double tol, int max_iterations) {
  NeutralPoint out;
  out.symmetry = s_;
  NeutralEvaluation e;
  for (int it = 0; it <= max_iterations; ++it) {
    try {
      e = evaluate(z);
    } catch (const std::exception& ex) {
      out.message = std::string("base state failed: ") + ex.what();
      return out;
    }
    const double r = e.F.lpNorm<Eigen::Infinity>();
    out.residuals.push_back(r);
    if (!std::isfinite(r)) {
      out.message = "non-finite residual";
      return out;
    }
    if (r < tol) {
      out.converged = true;
      break;
    }
    if (it == max_iterations) break;
    const Eigen::Vector3d dz = jacobian(z, e).partialPivLu().solve(-e.F);
    // Keep K and mu positive, and mu within a factor 1.5 a step: halve a step that would not.
    // (Unbounded, Newton from point A's guess at e_p = 1, where there is no boundary, walked to
    // width 3e-8, where the base state is satisfied to its row scale trivially.)
    double t = 1.0;
    while ((z(1) + t * dz(1) <= 0 || z(2) + t * dz(2) <= 0 || std::abs(t * dz(2)) > 0.5 * std::abs(z(2))) && t > 1e-3) t *= 0.5;
    z += t * dz;
  }
  if (!out.converged) {
    out.omega = z(0), out.K = z(1), out.mu = z(2);  // the last iterate, for the caller's diagnosis
    std::ostringstream m;
    m << "bordered Newton did not converge in " << max_iterations << " iterations, last residual "
      << out.residuals.back() << " at omega = " << z(0) << ", K = " << z(1) << ", "
      << problem_.parameters()[mu_].name << " = " << z(2)
      << (z(1) < 1e-3 ? " (K -> 0: a long-wave onset, where the optimal-K condition degenerates; bisect on the growth at small K instead)"
                      : " (no neutral point of this branch near the guess: move the guess)");
    out.message = m.str();
    return out;
  }
  out.omega = z(0);
  out.K = z(1);
  out.mu = z(2);
  out.p = p_;
  out.p[mu_] = z(2);
  // The converged null vectors are the next borders: the bordered matrix stays well conditioned.
  set_borders(e.phi, e.psi);
  return out;
}

namespace {
// Newton on the branch of the eigenpair (right, left) of class s at K, borders from its
// eigenvectors, the base state at p taken from the dense start (no second solve).
NeutralPoint solve_on_eigenpair(const PdeProblem& problem, const Grid& grid, const StabilityPoint& pt,
                                const std::vector<double>& p, int mu_index, double K, Symmetry s, cd omega,
                                const Eigen::VectorXcd& right, const Eigen::VectorXcd& left) {
  NeutralSystem ns(problem, grid, p, mu_index, s);
  ns.cache().insert(pt.state());
  ns.set_borders(right, left);
  return ns.solve(Eigen::Vector3d(omega.imag(), K, p[mu_index]));
}

// The right and left eigenvectors of the class pencil P at K for an eigenvalue omega known to
// round-off: two steps of inverse iteration each, from one LU shifted off omega by 1e-10
// relative (an exact shift could leave a zero pivot). Much cheaper than QZ's eigenvectors,
// which accumulate both of its transformations: the borders need only be near the null vectors.
std::pair<Eigen::VectorXcd, Eigen::VectorXcd> eigenvectors_near(const Pencil& P, double K, cd omega) {
  const Eigen::MatrixXcd B = P.B.cast<cd>();
  const cd sigma = omega + 1e-10 * std::max(std::abs(omega), 1.0);
  const DenseLU lu(P.L(K) - sigma * B);
  Eigen::VectorXcd right = Eigen::VectorXcd::Ones(P.size()), left = right;
  for (int step = 0; step < 2; ++step) {
    right = lu.solve(B * right);
    left = adjoint_solve(lu, B.adjoint() * left);
    right /= right.norm();
    left /= left.norm();
  }
  return {right, left};
}
}  // namespace

NeutralPoint solve_critical_point(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p, int mu_index,
                                  double K, const Symmetry* only) {
  const StabilityPoint pt(problem, grid, p);
  // One QZ per class without eigenvectors finds the least stable physical mode; its vectors
  // (the borders) by inverse iteration.
  const Mode m = least_stable(pt.dispersion(), K, only, false);
  const auto [right, left] = eigenvectors_near(pt.dispersion().pencil(m.symmetry).pencil, K, m.omega);
  return solve_on_eigenpair(problem, grid, pt, p, mu_index, K, m.symmetry, m.omega, right, left);
}

NeutralPoint solve_critical_point_near(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                       int mu_index, double K, Symmetry s, cd target) {
  const StabilityPoint pt(problem, grid, p);
  const auto raw = pt.dispersion().raw(K, s, true);
  const Eigenpair& e = nearest_eigenpair(raw, target);
  return solve_on_eigenpair(problem, grid, pt, p, mu_index, K, s, e.omega, e.right, e.left);
}

}  // namespace nc
