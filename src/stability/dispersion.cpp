#include "neutral/stability/dispersion.hpp"

#include <cmath>

namespace nc {

int check_resolution(int N) {
  int n2 = static_cast<int>(std::lround(1.5 * N));
  return n2 + (n2 % 2);
}

DispersionRelation::DispersionRelation(const BaseSystem& base, const BaseState& state, const BaseSystem& check,
                                       const BaseState& check_state, double tol)
    : base_(base), state_(state), tol_(tol) {
  const PdeProblem& pr = base.problem();
  const Pencil p = linearize(base, state, 0);
  sym_ = restrict_to_class(p, pr, base.grid().N, Symmetry::Symmetric);
  anti_ = restrict_to_class(p, pr, base.grid().N, Symmetry::Antisymmetric);
  const Pencil pc = linearize(check, check_state, 0);
  sym_checks_.push_back(restrict_to_class(pc, pr, check.grid().N, Symmetry::Symmetric));
  anti_checks_.push_back(restrict_to_class(pc, pr, check.grid().N, Symmetry::Antisymmetric));
  for (size_t v = 1; v < pr.wall_row_variants().size(); ++v) {
    const Pencil pv = linearize(base, state, static_cast<int>(v));
    sym_checks_.push_back(restrict_to_class(pv, pr, base.grid().N, Symmetry::Symmetric));
    anti_checks_.push_back(restrict_to_class(pv, pr, base.grid().N, Symmetry::Antisymmetric));
  }
}

std::vector<Eigenpair> DispersionRelation::raw(double K, Symmetry s, bool vectors) const {
  const ClassPencil& c = pencil(s);
  return generalized_eigen(c.pencil.L(K), c.pencil.B.cast<cd>(), vectors, vectors);
}

cd DispersionRelation::d_omega_dK(double K, Symmetry s, const Eigenpair& e) const {
  const ClassPencil& c = pencil(s);
  const cd num = e.left.dot(c.pencil.dL(K) * e.right);  // dot() conjugates its left argument
  const cd den = e.left.dot(c.pencil.B.cast<cd>() * e.right);
  return num / den;
}

std::vector<Mode> DispersionRelation::modes(double K, Symmetry s, int n, bool vectors) const {
  const auto fine = raw(K, s, vectors);
  std::vector<std::vector<Eigenpair>> checks;
  for (const ClassPencil& cc : s == Symmetry::Symmetric ? sym_checks_ : anti_checks_)
    checks.push_back(generalized_eigen(cc.pencil.L(K), cc.pencil.B.cast<cd>(), false, false));
  std::vector<Mode> out;
  for (const auto& e : fine) {
    bool kept = true;
    for (const auto& check : checks) {
      bool matched = false;
      for (const auto& c : check) matched = matched || std::abs(c.omega - e.omega) <= tol_ * std::abs(e.omega) + 1e-10;
      kept = kept && matched;
    }
    if (!kept) continue;
    Mode m;
    m.omega = e.omega;
    m.symmetry = s;
    m.K = K;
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
