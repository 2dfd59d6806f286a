#include "neutral/stability/sparse_dispersion.hpp"

#include <algorithm>
#include <cmath>

#include "neutral/stability/spectrum.hpp"

namespace nc {

SparseDispersion::SparseDispersion(const BaseSystem& base, const BaseState& state, const BaseSystem& check,
                                   const BaseState& check_state, double tol, bool keep_unconfirmed)
    : base_(base), tol_(tol), keep_unconfirmed_(keep_unconfirmed) {
  const PdeProblem& pr = base.problem();
  const Grid& g = base.grid();
  coarse_ = std::make_unique<BaseSystem>(pr, make_fd_grid(kShiftN, g.fd_order));
  const BaseState coarse_state = solve_base_state_from(*coarse_, state.p, interpolate_state(base, state, *coarse_));
  const NodeLinearization cn = linearize_nodes(*coarse_, coarse_state, 0, kShiftN / 2);
  coarse_sym_ = build_class_pencil(cn, pr, coarse_->grid(), Symmetry::Symmetric);
  coarse_anti_ = build_class_pencil(cn, pr, coarse_->grid(), Symmetry::Antisymmetric);
  auto classes = [&](const BaseSystem& sys, const BaseState& st, int variant, SparseClassPencil& sym,
                     SparseClassPencil& anti, const std::vector<std::vector<int>>& stencil) {
    const NodeLinearization nodes = linearize_nodes(sys, st, variant, sys.grid().N / 2);
    sym = build_sparse_class_pencil(nodes, pr, sys.grid(), stencil, Symmetry::Symmetric);
    anti = build_sparse_class_pencil(nodes, pr, sys.grid(), stencil, Symmetry::Antisymmetric);
  };
  const auto fine_stencil = stencils(g), check_stencil = stencils(check.grid());
  classes(base, state, 0, sym_, anti_, fine_stencil);
  sym_checks_.emplace_back();
  anti_checks_.emplace_back();
  classes(check, check_state, 0, sym_checks_.back(), anti_checks_.back(), check_stencil);
  for (size_t v = 1; v < pr.wall_row_variants().size(); ++v) {
    sym_checks_.emplace_back();
    anti_checks_.emplace_back();
    classes(base, state, static_cast<int>(v), sym_checks_.back(), anti_checks_.back(), fine_stencil);
  }
}

std::vector<Mode> SparseDispersion::modes(double K, Symmetry s, int n, bool vectors, Mode* unresolved) const {
  const ClassPencil& coarse = s == Symmetry::Symmetric ? coarse_sym_ : coarse_anti_;
  const auto candidates = generalized_eigen(coarse.pencil.L(K), coarse.pencil.B.cast<cd>(), false, false);
  const auto& checks = s == Symmetry::Symmetric ? sym_checks_ : anti_checks_;
  std::vector<Mode> out;
  std::vector<cd> seen;
  for (const auto& c : candidates) {
    Eigen::VectorXcd right;
    const cd omega = sparse_nearest_eigenvalue(pencil(s), K, c.omega, 1e-11, 40, vectors ? &right : nullptr);
    if (!std::isfinite(omega.real())) continue;
    // Two coarse eigenvalues can refine to the same fine one.
    bool duplicate = false;
    for (const cd& o : seen) duplicate = duplicate || std::abs(o - omega) <= 1e-9 * std::max(1.0, std::abs(omega));
    if (duplicate) continue;
    seen.push_back(omega);
    double worst = 0;
    for (const SparseClassPencil& cc : checks) {
      const cd lambda = sparse_nearest_eigenvalue(cc, K, omega, tol_, 6);
      const double d = std::isfinite(lambda.real())
                           ? std::max(0.0, std::abs(lambda - omega) - 1e-10) / std::max(std::abs(omega), 1e-300)
                           : HUGE_VAL;
      worst = std::max(worst, d);
      if (worst > kSpuriousDistance) break;
    }
    Mode m;
    if (!judge_mode(omega, s, K, worst, tol_, keep_unconfirmed_, base_.grid(), out.empty(), unresolved, m)) continue;
    if (vectors) m.q = pencil(s).expand.cast<cd>() * right;
    out.push_back(std::move(m));
    if (static_cast<int>(out.size()) >= n) break;
  }
  std::stable_sort(out.begin(), out.end(), [](const Mode& a, const Mode& b) { return a.growth() > b.growth(); });
  return out;
}

cd SparseDispersion::check_eigenvalue(double K, Symmetry s, cd sigma) const {
  return sparse_nearest_eigenvalue((s == Symmetry::Symmetric ? sym_checks_ : anti_checks_).front(), K, sigma, 1e-11, 40);
}

cd SparseDispersion::eigenvalue_near(double K, Symmetry s, cd sigma) const {
  return sparse_nearest_eigenvalue(pencil(s), K, sigma, 1e-11, 40);
}

cd SparseDispersion::d_omega_dK(double K, Symmetry s, const Eigenpair& e) const {
  const SparseClassPencil& c = pencil(s);
  return e.left.dot(c.dL(K) * e.right) / e.left.dot(c.B * e.right);
}

}  // namespace nc
