#include "neutral/stability/dispersion.hpp"
#include "neutral/stability/dense_lu.hpp"
#include "neutral/stability/inverse_iteration.hpp"
#include "neutral/stability/sparse_dispersion.hpp"

#include <cmath>
#include <stdexcept>

namespace nc {

const Eigenpair& nearest_eigenpair(const std::vector<Eigenpair>& pairs, cd target) {
  if (pairs.empty()) throw std::runtime_error("no finite eigenvalue");
  const Eigenpair* e = &pairs.front();
  for (const auto& r : pairs)
    if (std::abs(r.omega - target) < std::abs(e->omega - target)) e = &r;
  return *e;
}

int check_resolution(int N) {
  int n2 = static_cast<int>(std::lround(1.5 * N));
  return n2 + (n2 % 2);
}


DispersionRelation::DispersionRelation(const BaseSystem& base, const BaseState& state, const BaseSystem& check,
                                       const BaseState& check_state, double tol, bool keep_unconfirmed, bool screening)
    : base_(base), state_(state), tol_(tol), keep_unconfirmed_(keep_unconfirmed), screening_(screening) {
  if (uses_sparse(base.grid())) {
    sparse_ = std::make_shared<const SparseDispersion>(base, state, check, check_state, tol, keep_unconfirmed);
    return;
  }
  const PdeProblem& pr = base.problem();
  // The class pencils straight from the AD node coefficients of the half grid (equal entry by
  // entry to restricting the full pencil, at a fraction of its cost: no full matrices).
  auto classes = [&](const BaseSystem& sys, const BaseState& st, int variant, ClassPencil& sym, ClassPencil& anti) {
    const NodeLinearization nodes = linearize_nodes(sys, st, variant, class_first_node(pr, sys.grid().N));
    sym = build_class_pencil(nodes, pr, sys.grid(), Symmetry::Symmetric);
    anti = build_class_pencil(nodes, pr, sys.grid(), Symmetry::Antisymmetric);
  };
  classes(base, state, 0, sym_, anti_);
  sym_checks_.emplace_back();
  anti_checks_.emplace_back();
  classes(check, check_state, 0, sym_checks_.back(), anti_checks_.back());
  for (size_t v = 1; v < pr.wall_row_variants().size(); ++v) {
    sym_checks_.emplace_back();
    anti_checks_.emplace_back();
    classes(base, state, static_cast<int>(v), sym_checks_.back(), anti_checks_.back());
  }
}

bool nearest_eigenpair(const Pencil& P, double K, cd sigma, Eigenpair& out) {
  const Eigen::MatrixXcd A = P.L(K), B = P.B.cast<cd>();
  if (eigenpair_near(A, B, sigma, out)) return true;
  const auto raw = generalized_eigen(A, B, true, true);
  if (raw.empty()) return false;
  out = nearest_eigenpair(raw, sigma);
  return true;
}

namespace {
// The pencil's eigenvalue nearest sigma: shift-invert iteration from sigma converges to it
// (one LU, a few solves). Cheaper than a second full QZ. HUGE_VAL if the iteration breaks down.
cd nearest_eigenvalue(const Pencil& P, double K, cd sigma, double tol, int iterations = 6) {
  const Eigen::MatrixXcd B = P.B.cast<cd>();
  const DenseLU lu(P.L(K) - sigma * B);  // no rcond() wanted: without PartialPivLU's L1 norm
  return inverse_iteration(lu, B, sigma, tol, iterations);
}

// The distance from sigma to the pencil's eigenvalue nearest it, relative to |sigma| (with an
// absolute floor of 1e-10).
double relative_distance_to_eigenvalue(const Pencil& P, double K, cd sigma, double tol) {
  const cd lambda = nearest_eigenvalue(P, K, sigma, tol);
  if (!std::isfinite(lambda.real())) return HUGE_VAL;
  return std::max(0.0, std::abs(lambda - sigma) - 1e-10) / std::max(std::abs(sigma), 1e-300);
}
}  // namespace

const ClassPencil& DispersionRelation::pencil(Symmetry s) const {
  if (sparse_)
    throw std::logic_error("no dense class pencil on " + base_.grid().describe() + " (above fd N = " +
                           std::to_string(kSparseFrom) + " the sparse path is used)");
  return s == Symmetry::Symmetric ? sym_ : anti_;
}

const ClassPencil& DispersionRelation::check_pencil(Symmetry s) const {
  if (sparse_) throw std::logic_error("no dense check pencil on " + base_.grid().describe());
  return (s == Symmetry::Symmetric ? sym_checks_ : anti_checks_).front();
}

cd DispersionRelation::check_eigenvalue(double K, Symmetry s, cd sigma) const {
  if (sparse_) return sparse_->check_eigenvalue(K, s, sigma);
  // To round-off: these values are differenced for error estimates.
  return nearest_eigenvalue((s == Symmetry::Symmetric ? sym_checks_ : anti_checks_).front().pencil, K, sigma, 1e-11, 40);
}

cd DispersionRelation::eigenvalue_near(double K, Symmetry s, cd sigma) const {
  if (sparse_) return sparse_->eigenvalue_near(K, s, sigma);
  return nearest_eigenvalue(pencil(s).pencil, K, sigma, 1e-11, 40);
}

std::vector<Eigenpair> DispersionRelation::raw(double K, Symmetry s, bool vectors) const {
  if (sparse_)
    throw std::runtime_error("no full spectrum on " + base_.grid().describe() + ": above fd N = " +
                             std::to_string(kSparseFrom) + " only the modes near a coarse grid's are computed");
  const ClassPencil& c = pencil(s);
  if (c.pencil.size() == 0) return {};  // the absent A class of a problem without the symmetry
  if (screening_ && !vectors) return screening_eigenvalues(c.pencil.L(K), c.pencil.B.cast<cd>());
  return generalized_eigen(c.pencil.L(K), c.pencil.B.cast<cd>(), vectors, vectors);
}

cd DispersionRelation::d_omega_dK(double K, Symmetry s, const Eigenpair& e) const {
  if (sparse_) return sparse_->d_omega_dK(K, s, e);
  return nc::d_omega_dK(pencil(s).pencil, K, e);
}

cd d_omega_dK(const Pencil& P, double K, const Eigenpair& e) {
  const cd num = e.left.dot(P.dL(K) * e.right);  // dot() conjugates its left argument
  const cd den = e.left.dot(P.B.cast<cd>() * e.right);
  return num / den;
}

bool judge_mode(cd omega, Symmetry s, double K, double worst, double tol, bool keep_unconfirmed, const Grid& grid,
                bool first, Mode* unresolved, Mode& m) {
  const bool confirmed = worst <= tol;
  if (!confirmed && (!keep_unconfirmed || worst > kSpuriousDistance)) {
    // A growing mode above every accepted one that no check proves spurious (every other
    // computation reproduces it to within kSpuriousDistance, not to the tolerance): a
    // physical mode the grid does not resolve (the base state too coarse, e.g. a near-packed
    // core), not a spurious one (those move at O(1) with the wall row). The caller decides
    // whether it matters. (To 1e-2 only until session 12: one between 1e-2 and 0.1 was
    // dropped without a word, issue 10.)
    if (unresolved && first && omega.real() > 0 && worst <= kSpuriousDistance && omega.real() > unresolved->growth()) {
      unresolved->omega = omega;
      unresolved->symmetry = s;
      unresolved->K = K;
    }
    return false;
  }
  m.omega = omega;
  m.symmetry = s;
  m.K = K;
  m.confirmed = confirmed;
  m.error = std::max(error_factor(grid) * worst, eigenvalue_floor(grid));
  return true;
}

SolveError unresolved_mode_error(const Mode& unresolved, const Grid& grid, double top) {
  return SolveError("unresolved: at K = " + std::to_string(unresolved.K) + " a growing " +
                    std::string(1, symmetry_code(unresolved.symmetry)) + " mode (Re Omega = " +
                    std::to_string(unresolved.growth()) + ") is not resolved to the spurious-mode tolerance on " +
                    grid.describe() + " and grows faster than every resolved mode (" +
                    (std::isfinite(top) ? std::to_string(top) : std::string("none resolved")) + "); increase discretization.N");
}

std::vector<Mode> DispersionRelation::modes(double K, Symmetry s, int n, bool vectors, Mode* unresolved) const {
  if (sparse_) return sparse_->modes(K, s, n, vectors, unresolved);
  const auto fine = raw(K, s, vectors);
  const auto& checks = s == Symmetry::Symmetric ? sym_checks_ : anti_checks_;
  std::vector<Mode> out;
  for (const auto& e : fine) {
    double worst = 0;
    for (const ClassPencil& cc : checks) {
      worst = std::max(worst, relative_distance_to_eigenvalue(cc.pencil, K, e.omega, tol_));
      if (worst > kSpuriousDistance) break;  // proved spurious: the other checks cannot save it
    }
    Mode m;
    if (!judge_mode(e.omega, s, K, worst, tol_, keep_unconfirmed_, base_.grid(), out.empty(), unresolved, m)) continue;
    if (vectors) {
      m.q = pencil(s).expand.cast<cd>() * e.right;
      m.left = e.left;
    }
    out.push_back(std::move(m));
    if (static_cast<int>(out.size()) >= n) break;
  }
  return out;
}

}  // namespace nc
