#include "neutral/base/base_system.hpp"
#include "neutral/core/work_counters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/UmfPackSupport>

namespace nc {

BaseSystem::BaseSystem(const PdeProblem& problem, Grid grid)
    : problem_(problem),
      grid_(std::move(grid)),
      n_base_(static_cast<int>(problem.base_fields().size())),
      n_scalar_(static_cast<int>(problem.base_constraints().size())),
      rows_(problem.base_rows()),
      wall_row_(problem.n_fields(), false),
      constraints_(problem.base_constraints()) {
  for (int r : problem.wall_rows()) wall_row_[r] = true;
  if (uses_sparse(grid_)) stencils_ = stencils(grid_);
}

std::vector<std::string> BaseSystem::parameter_names() const {
  std::vector<std::string> names;
  for (const auto& info : problem_.parameters()) names.push_back(info.name);
  return names;
}

std::vector<double> BaseSystem::with_unknowns(const Eigen::VectorXd& x, const std::vector<double>& p) const {
  std::vector<double> q = p;
  for (int j = 0; j < n_scalar_; ++j) q[constraints_[j].unknown_param] = x(scalar_offset() + j);
  return q;
}

// Base rows at node i: the PDE inside, the declared wall conditions at the two walls.
template <class S>
void BaseSystem::node_residual(int i, const S* p, const Jet<S>* b, S* out) const {
  const int nf = problem_.n_fields();
  std::vector<Jet<S>> q(nf);
  problem_.base_to_full(p, b, q.data());
  std::vector<S> r(nf), rw(nf);
  const std::vector<S> q_t(nf, S(0));
  problem_.interior(p, grid_.y(i), q.data(), q_t.data(), r.data());
  const bool at_wall = (i == 0 || i == grid_.N);
  if (at_wall) problem_.wall(i == 0 ? -1 : +1, p, q.data(), rw.data());
  for (int k = 0; k < n_base_; ++k) out[k] = (at_wall && wall_row_[rows_[k]]) ? rw[rows_[k]] : r[rows_[k]];
}

bool BaseSystem::residual(const Eigen::VectorXd& x, const std::vector<double>& p0, Eigen::VectorXd& f) const {
  const int n = grid_.n_nodes();
  const std::vector<double> p = with_unknowns(x, p0);
  f.setZero(size());
  std::vector<Eigen::VectorXd> d1(n_base_), d2(n_base_);
  for (int k = 0; k < n_base_; ++k) {
    d1[k] = grid_.D1 * x.segment(k * n, n);
    d2[k] = grid_.D2 * x.segment(k * n, n);
  }
  std::vector<Jet<double>> b(n_base_), q(problem_.n_fields());
  std::vector<double> out(n_base_);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n_base_; ++k) b[k] = Jet<double>(x(k * n + i), 0, d1[k](i), 0, 0, d2[k](i));
    node_residual(i, p.data(), b.data(), out.data());
    for (int k = 0; k < n_base_; ++k) f(k * n + i) = out[k];
    problem_.base_to_full(p.data(), b.data(), q.data());
    for (int j = 0; j < n_scalar_; ++j) f(scalar_offset() + j) += grid_.w(i) * problem_.constraint_integrand(j, p.data(), q.data());
  }
  for (int j = 0; j < n_scalar_; ++j) f(scalar_offset() + j) -= p[constraints_[j].target_param];
  return f.allFinite();
}

bool BaseSystem::jacobian(const Eigen::VectorXd& x, const std::vector<double>& p0, Eigen::MatrixXd& J) const {
  return derivatives(x, p0, &J, {}, nullptr);
}

bool BaseSystem::jacobian(const Eigen::VectorXd& x, const std::vector<double>& p0, Eigen::MatrixXd& J,
                          Eigen::MatrixXd* dfdp) const {
  return derivatives(x, p0, &J, dfdp ? given_parameters() : std::vector<int>{}, dfdp);
}

std::vector<int> BaseSystem::given_parameters() const {
  std::vector<int> k;
  for (int m = 0; m < problem_.n_params(); ++m) {
    bool unknown = false;
    for (const auto& c : constraints_) unknown = unknown || c.unknown_param == m;
    if (!unknown) k.push_back(m);
  }
  return k;
}

bool BaseSystem::derivatives(const Eigen::VectorXd& x, const std::vector<double>& p0, Eigen::MatrixXd* J,
                             const std::vector<int>& columns, Eigen::MatrixXd* dfdp) const {
  return derivatives_into(x, p0, J, nullptr, columns, dfdp);
}

bool BaseSystem::sparse_derivatives(const Eigen::VectorXd& x, const std::vector<double>& p0,
                                    Eigen::SparseMatrix<double>* J, const std::vector<int>& columns,
                                    Eigen::MatrixXd* dfdp) const {
  if (!J) return derivatives_into(x, p0, nullptr, nullptr, columns, dfdp);
  if (stencils_.empty()) throw std::logic_error("sparse_derivatives: the grid " + grid_.describe() + " is not sparse");
  std::vector<Eigen::Triplet<double>> t;
  const bool ok = derivatives_into(x, p0, nullptr, &t, columns, dfdp);
  J->resize(size(), size());
  J->setFromTriplets(t.begin(), t.end());
  J->makeCompressed();
  return ok && Eigen::Map<const Eigen::VectorXd>(J->valuePtr(), J->nonZeros()).allFinite();
}

bool BaseSystem::derivatives_into(const Eigen::VectorXd& x, const std::vector<double>& p0, Eigen::MatrixXd* J,
                                  std::vector<Eigen::Triplet<double>>* triplets, const std::vector<int>& columns,
                                  Eigen::MatrixXd* dfdp) const {
  if (J || triplets) ++work_counters().base_jacobians;
  const bool jac = J || triplets;
  const int n = grid_.n_nodes();
  const int np = problem_.n_params();
  // Per node the AD directions are (value, d/dY, d2/dY2) of each base field and the base
  // unknowns (for J), then the parameters of `columns` (for dF/dp): forward AD costs in
  // proportion to the directions. Every base value and parameter is still an AD variable (with
  // zero derivatives where not seeded): Sacado's formula for an operation depends on which
  // operands carry derivatives (x / c with c constant is dx / c, with c a variable (dx c - x dc)
  // / c^2), so that J and each column equal, bit for bit, those of a pass seeding everything.
  std::vector<int> dir(np, -1);
  int nd = 0;
  if (jac) {
    nd = 3 * n_base_;
    for (const auto& c : constraints_) dir[c.unknown_param] = nd++;
  }
  if (dfdp)
    for (int m : columns) dir[m] = nd++;
  require_directions(nd, "the base Jacobian of " + problem_.name());
  const std::vector<double> p = with_unknowns(x, p0);
  if (J) J->setZero(size(), size());
  if (dfdp) dfdp->setZero(size(), np);
  std::vector<Eigen::VectorXd> d1(n_base_), d2(n_base_);
  for (int k = 0; k < n_base_; ++k) {
    d1[k] = grid_.D1 * x.segment(k * n, n);
    d2[k] = grid_.D2 * x.segment(k * n, n);
  }
  std::vector<Fad> pf(np);
  for (int m = 0; m < np; ++m) pf[m] = dir[m] >= 0 ? Fad(nd, dir[m], p[m]) : Fad(nd, p[m]);
  std::vector<Jet<Fad>> b(n_base_), q(problem_.n_fields());
  std::vector<Fad> out(n_base_);
  auto scatter = [&](int row, int i, const Fad& r) {
    if (triplets) {
      for (int k = 0; k < n_base_; ++k) {
        const double cv = r.dx(3 * k), cy = r.dx(3 * k + 1), cyy = r.dx(3 * k + 2);
        for (int j : stencils_[i]) {
          const double v = cy * grid_.D1(i, j) + cyy * grid_.D2(i, j) + (j == i ? cv : 0.0);
          if (v != 0.0) triplets->emplace_back(row, k * n + j, v);
        }
      }
      for (int j = 0; j < n_scalar_; ++j)
        triplets->emplace_back(row, scalar_offset() + j, r.dx(dir[constraints_[j].unknown_param]));
    }
    if (J) {
      for (int k = 0; k < n_base_; ++k) {
        const double cv = r.dx(3 * k), cy = r.dx(3 * k + 1), cyy = r.dx(3 * k + 2);
        J->block(row, k * n, 1, n) += cy * grid_.D1.row(i) + cyy * grid_.D2.row(i);
        (*J)(row, k * n + i) += cv;
      }
      for (int j = 0; j < n_scalar_; ++j) (*J)(row, scalar_offset() + j) += r.dx(dir[constraints_[j].unknown_param]);
    }
    if (dfdp)
      for (int m : columns) (*dfdp)(row, m) += r.dx(dir[m]);
  };
  auto seeded = [&](int direction, double v) { return jac ? Fad(nd, direction, v) : Fad(nd, v); };
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n_base_; ++k)
      b[k] = Jet<Fad>(seeded(3 * k, x(k * n + i)), Fad(0.0), seeded(3 * k + 1, d1[k](i)), Fad(0.0), Fad(0.0),
                      seeded(3 * k + 2, d2[k](i)));
    node_residual(i, pf.data(), b.data(), out.data());
    for (int k = 0; k < n_base_; ++k) scatter(k * n + i, i, out[k]);
    problem_.base_to_full(pf.data(), b.data(), q.data());
    for (int j = 0; j < n_scalar_; ++j) {
      Fad g = grid_.w(i) * problem_.constraint_integrand(j, pf.data(), q.data());
      scatter(scalar_offset() + j, i, g);
    }
  }
  if (dfdp)
    for (int j = 0; j < n_scalar_; ++j)
      if (dir[constraints_[j].target_param] >= 0) (*dfdp)(scalar_offset() + j, constraints_[j].target_param) -= 1.0;
  if (J) return J->allFinite();
  return !dfdp || dfdp->allFinite();
}

Eigen::VectorXd BaseSystem::guess(std::vector<double>& p) const {
  const int n = grid_.n_nodes();
  Eigen::VectorXd x(size());
  std::vector<double> b(n_base_);
  for (int i = 0; i < n; ++i) {
    problem_.base_guess(p.data(), grid_.y(i), b.data());
    for (int k = 0; k < n_base_; ++k) x(k * n + i) = b[k];
  }
  for (int j = 0; j < n_scalar_; ++j) x(scalar_offset() + j) = p[constraints_[j].unknown_param];
  return x;
}

std::vector<std::vector<Jet<double>>> BaseSystem::full_state(const Eigen::VectorXd& x, const std::vector<double>& p0) const {
  const int n = grid_.n_nodes();
  const std::vector<double> p = with_unknowns(x, p0);
  std::vector<std::vector<Jet<double>>> out(n, std::vector<Jet<double>>(problem_.n_fields()));
  std::vector<Jet<double>> b(n_base_);
  std::vector<Eigen::VectorXd> d1(n_base_), d2(n_base_);
  for (int k = 0; k < n_base_; ++k) {
    d1[k] = grid_.D1 * x.segment(k * n, n);
    d2[k] = grid_.D2 * x.segment(k * n, n);
  }
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n_base_; ++k) b[k] = Jet<double>(x(k * n + i), 0, d1[k](i), 0, 0, d2[k](i));
    problem_.base_to_full(p.data(), b.data(), out[i].data());
  }
  return out;
}

namespace {
// max_i |F_i| / (|J| |x|)_i: the componentwise (Oettli-Prager) backward error of x, each row
// measured against the size of the terms it sums. A row whose terms all vanish counts only if
// F vanishes there too.
double backward_error(const Eigen::VectorXd& f, const Eigen::VectorXd& row_scale) {
  double worst = 0;
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    const double a = std::abs(f(i));
    if (a == 0) continue;
    worst = std::max(worst, row_scale(i) > 0 ? a / row_scale(i) : HUGE_VAL);
  }
  return worst;
}
}  // namespace

NewtonResult solve_newton(const ParametrizedSystem& system, Eigen::VectorXd& x, const std::vector<double>& p,
                          const NewtonOptions& options) {
  NewtonResult res;
  Eigen::VectorXd f, trial_f;
  Eigen::MatrixXd J, absJ;
  Eigen::SparseMatrix<double> Js, absJs;
  const bool sparse = system.prefers_sparse();
  if (!system.residual(x, p, f)) {
    res.message = "residual not finite at the starting point";
    res.residual = HUGE_VAL;
    return res;
  }
  double norm = f.lpNorm<Eigen::Infinity>();
  res.residual_history.push_back(norm);
  // Converged: F below the absolute tolerance, or Newton stalled at the round-off floor, which
  // on a fine grid lies above any absolute tolerance (rows of D2 grow like N^4): the floor is
  // recognised by the backward error, which stays near 1e-16 whatever N.
  bool have_jacobian = false;
  auto relative = [&] {
    if (!have_jacobian) return HUGE_VAL;
    return backward_error(f, sparse ? Eigen::VectorXd(absJs * x.cwiseAbs()) : Eigen::VectorXd(absJ * x.cwiseAbs()));
  };
  for (int it = 0; it < options.max_iterations; ++it) {
    if (norm < options.tolerance) {
      res.converged = true;
      break;
    }
    Eigen::VectorXd dx;
    if (sparse) {
      if (!system.sparse_jacobian(x, p, Js)) {
        res.message = "Jacobian not finite";
        break;
      }
      absJs = Js.cwiseAbs();
      have_jacobian = true;
      res.relative_residual = relative();
      const Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu(Js);
      if (lu.info() != Eigen::Success) {
        res.message = "singular Jacobian (the sparse LU failed)";
        break;
      }
      const Eigen::VectorXd rhs = -f;  // Eigen's UMFPACK solve takes a plain vector only
      dx = lu.solve(rhs);
    } else {
      if (!system.jacobian(x, p, J)) {
        res.message = "Jacobian not finite";
        break;
      }
      absJ = J.cwiseAbs();
      have_jacobian = true;
      res.relative_residual = relative();
      Eigen::PartialPivLU<Eigen::MatrixXd> lu(J);
      dx = lu.solve(-f);
    }
    // Backtrack until the residual decreases (or the step leaves the domain no longer).
    double t = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls, t *= 0.5) {
      Eigen::VectorXd trial = x + t * dx;
      if (system.residual(trial, p, trial_f) && trial_f.lpNorm<Eigen::Infinity>() < (1.0 - 1e-4 * t) * norm) {
        x = trial;
        f = trial_f;
        accepted = true;
        break;
      }
    }
    res.iterations = it + 1;
    if (!accepted) {
      // No decrease is possible once F is at round-off: that is convergence, not failure.
      if (norm < options.roundoff_tolerance || res.relative_residual < options.relative_roundoff_tolerance)
        res.converged = true;
      else res.message = "line search failed";
      break;
    }
    const double previous = norm;
    norm = f.lpNorm<Eigen::Infinity>();
    res.residual_history.push_back(norm);
    res.relative_residual = relative();
    // At the round-off floor (rows of size width^2 put it above a fixed tolerance) Newton
    // stops contracting: a full step that no longer reduces F fourfold there is convergence.
    // With the backward error at the floor, a damped step (the line search finding noise) is too.
    const bool stalled = norm > 0.25 * previous || dx.lpNorm<Eigen::Infinity>() <= 1e-11 * (1.0 + x.lpNorm<Eigen::Infinity>());
    if ((t == 1.0 && norm < options.roundoff_tolerance && stalled) ||
        (res.relative_residual < options.relative_roundoff_tolerance && (stalled || t < 1.0))) {
      res.converged = true;
      break;
    }
  }
  res.residual = norm;
  if (norm < options.tolerance) res.converged = true;
  if (!res.converged && res.message.empty()) {
    std::ostringstream m;
    m << "no convergence in " << options.max_iterations << " iterations";
    res.message = m.str();
  }
  return res;
}

}  // namespace nc
