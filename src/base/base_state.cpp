#include "neutral/base/base_state.hpp"
#include "neutral/core/work_counters.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/UmfPackSupport>

#include "neutral/continuation/arclength.hpp"

namespace nc {
namespace {

std::string describe(const BaseSystem& s, const std::vector<double>& p) {
  std::ostringstream o;
  const auto info = s.problem().parameters();
  for (size_t k = 0; k < info.size(); ++k)
    if (info[k].user_set()) o << (o.tellp() ? ", " : "") << info[k].name << " = " << p[k];
  o << ", " << s.grid().describe();
  return o.str();
}

// Whether the grid resolves the converged state x (at parameters p): the worst resolution_tail
// over the fields, named, with the advice to refine when it exceeds kUnresolved. Appended to
// every failure that has a converged state to look at, so that the message says whether the
// grid is the likely cause.
constexpr double kUnresolved = 1e-6;

// "last residual 3.2e-07 (backward error 1.1e-15)": the max-norm of F and, once a Jacobian was
// formed, the residual relative to the row scale |J| |x| that the Newton tolerance is set on.
std::string residual_text(const NewtonResult& r) {
  std::ostringstream o;
  o.precision(2);
  o << "last residual " << r.residual;
  if (std::isfinite(r.relative_residual)) o << " (backward error " << r.relative_residual << ")";
  return o.str();
}

std::string resolution_note(const BaseSystem& s, const Eigen::VectorXd& x, const std::vector<double>& p,
                            const std::string& where) {
  BaseState st;
  st.x = x;
  st.p = s.with_unknowns(x, p);
  const auto q = nodal_fields(s, st);
  const auto fields = s.problem().fields();
  double worst = 0;
  std::string name;
  for (size_t f = 0; f < q.size(); ++f) {
    const double t = resolution_tail(s.grid(), Eigen::Map<const Eigen::VectorXd>(q[f].data(), q[f].size()));
    if (!(t <= worst)) worst = t, name = fields[f].name;  // NaN counts as the worst
  }
  std::ostringstream o;
  o.precision(2);
  o << "; the last converged state (" << where << ") ";
  if (worst > kUnresolved || !std::isfinite(worst))
    o << "is under-resolved on " << s.grid().describe() << " (field " << name << ": resolution tail " << worst
      << " > " << kUnresolved << "): the likely cause is the grid, increase discretization.N";
  else
    o << "is resolved on " << s.grid().describe() << " (resolution tail " << worst << " <= " << kUnresolved
      << "), so the grid is not the likely cause";
  return o.str();
}

BaseState finish(const BaseSystem& system, Eigen::VectorXd x, const std::vector<double>& p, const NewtonResult& r) {
  BaseState st;
  st.x = std::move(x);
  st.p = system.with_unknowns(st.x, p);
  st.newton = r;
  st.residual = r.residual;
  return st;
}

}  // namespace

BaseState solve_base_state_from(const BaseSystem& system, const std::vector<double>& p, const BaseState& warm) {
  ++work_counters().base_solves;
  if (warm.p.size() != p.size()) throw std::invalid_argument("solve_base_state_from: the warm state has no parameters");
  // Natural continuation from the warm state to p along the straight line in parameter space,
  // each step started from the tangent predictor x + dx/dt dt, dx/dt = -F_x^-1 F_p (p - p_warm)
  // (AD for both); a failed step is halved. One full step is the usual case.
  const std::vector<BaseConstraint>& cons = system.constraints();
  auto is_unknown = [&](size_t k) {
    for (const auto& c : cons)
      if (c.unknown_param == static_cast<int>(k)) return true;
    return false;
  };
  Eigen::VectorXd dp = Eigen::VectorXd::Zero(static_cast<int>(p.size()));
  std::vector<int> moved;  // only their columns of F_p multiply a non-zero dp
  for (size_t k = 0; k < p.size(); ++k)
    if (!is_unknown(k) && p[k] != warm.p[k]) dp(k) = p[k] - warm.p[k], moved.push_back(static_cast<int>(k));
  auto params_at = [&](double t) {
    std::vector<double> q = warm.p;
    for (size_t k = 0; k < p.size(); ++k)
      if (!is_unknown(k)) q[k] = t >= 1.0 ? p[k] : warm.p[k] + t * dp(k);
    return q;
  };
  Eigen::VectorXd x = warm.x;
  double t = 0, dt = 1;
  NewtonResult r;
  if (dp.lpNorm<Eigen::Infinity>() == 0) {
    r = solve_newton(system, x, p);
    if (!r.converged)
      throw SolveError("base state: Newton failed (" + r.message + ") at " + describe(system, p) + ", " + residual_text(r) +
                       resolution_note(system, warm.x, warm.p, "the warm start"));
    return finish(system, x, p, r);
  }
  while (t < 1.0) {
    const double t1 = std::min(1.0, t + dt);
    Eigen::MatrixXd J, dfdp;
    Eigen::VectorXd trial = x;
    if (system.prefers_sparse()) {
      Eigen::SparseMatrix<double> Js;
      if (system.sparse_derivatives(x, params_at(t), &Js, moved, &dfdp)) {
        const Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu(Js);
        const Eigen::VectorXd rhs = -(dfdp * dp);  // Eigen's UMFPACK solve takes a plain vector only
        const Eigen::VectorXd tangent = lu.solve(rhs);
        if (lu.info() == Eigen::Success && tangent.allFinite()) trial += (t1 - t) * tangent;
      }
    } else if (system.derivatives(x, params_at(t), &J, moved, &dfdp)) {
      const Eigen::VectorXd tangent = J.partialPivLu().solve(-(dfdp * dp));
      if (tangent.allFinite()) trial += (t1 - t) * tangent;
    }
    const std::vector<double> q = params_at(t1);
    r = solve_newton(system, trial, q);
    if (r.converged) {
      x = trial;
      t = t1;
      dt = std::min(1.0, 2 * dt);
    } else if ((dt *= 0.5) < 1.0 / 64) {
      throw SolveError("base state: Newton failed (" + r.message + ") at " + describe(system, q) +
                       " continuing from a solved state at " + describe(system, warm.p) + ", " + residual_text(r) +
                       resolution_note(system, x, params_at(t), "the last converged state"));
    }
  }
  return finish(system, x, p, r);
}

BaseState solve_base_state(const BaseSystem& system, const std::vector<double>& p) {
  ++work_counters().base_solves;
  std::vector<double> pg = p;
  Eigen::VectorXd x = system.guess(pg);
  NewtonResult r = solve_newton(system, x, p);
  if (r.converged) return finish(system, x, p, r);

  // Homotopy from the problem's defaults, one differing parameter at a time.
  const auto info = system.problem().parameters();
  std::vector<double> q(info.size());
  for (size_t k = 0; k < info.size(); ++k) q[k] = info[k].default_value;
  Eigen::VectorXd y = system.guess(q);
  NewtonResult r0 = solve_newton(system, y, q);
  if (!r0.converged)
    throw SolveError("base state: Newton failed from the guess (" + r.message + ", " + residual_text(r) +
                     ") and at the defaults, at " + describe(system, p));
  for (size_t k = 0; k < info.size(); ++k) {
    if (!info[k].user_set() || q[k] == p[k]) continue;
    ArclengthOptions o;
    o.parameter = info[k].name;
    o.start = q[k];
    o.stop = p[k];
    o.initial_step = 0.1 * std::abs(p[k] - q[k]);
    o.max_step = 0.25 * std::abs(p[k] - q[k]);
    o.min_step = 1e-8 * std::max(1.0, std::abs(p[k]));
    o.tolerance = 1e-8;
    const ArclengthResult c = continue_arclength(system, y, q, o);
    if (!c.finished) {
      std::vector<double> last = q;
      last[k] = c.points.empty() ? q[k] : c.points.back().value;
      throw SolveError("base state: Newton from the guess failed (" + r.message + ") and " + c.message + ", at " +
                       describe(system, p) +
                       resolution_note(system, c.points.empty() ? y : c.points.back().x, last,
                                       info[k].name + " = " + std::to_string(last[k])));
    }
    y = c.points.back().x;
    q[k] = p[k];
  }
  const Eigen::VectorXd continued = y;  // Newton overwrites y
  r = solve_newton(system, y, p);
  if (!r.converged)
    throw SolveError("base state: Newton failed after continuation (" + r.message + ") at " + describe(system, p) +
                     ", " + residual_text(r) + resolution_note(system, continued, q, "the end of the continuation"));
  return finish(system, y, p, r);
}

BaseState interpolate_state(const BaseSystem& from, const BaseState& state, const BaseSystem& to) {
  BaseState warm;
  const int n = from.grid().n_nodes(), n2 = to.grid().n_nodes(), nb = from.n_base_fields();
  warm.x.resize(to.size());
  for (int k = 0; k < nb; ++k) {
    const Eigen::VectorXd f = state.x.segment(k * n, n);
    for (int i = 0; i < n2; ++i) warm.x(k * n2 + i) = interpolate(from.grid(), f, to.grid().y(i));
  }
  warm.x.tail(to.size() - nb * n2) = state.x.tail(from.size() - nb * n);
  warm.p = state.p;
  return warm;
}

std::vector<double> summary_errors(const BaseSystem& system, const BaseState& state, const BaseSystem& check,
                                   BaseState* check_state) {
  const BaseState fine = solve_base_state_from(check, state.p, interpolate_state(system, state, check));
  const auto a = summarize(system, state), b = summarize(check, fine);
  const double factor = error_factor(system.grid()), floor = base_state_floor(system.grid());
  std::vector<double> e;
  for (size_t k = 0; k < a.size(); ++k) {
    const double scale = std::max(std::abs(b[k].second), 1e-300);
    e.push_back(std::max(factor * std::abs(a[k].second - b[k].second) / scale, floor));
  }
  if (check_state) *check_state = fine;
  return e;
}

std::vector<std::vector<double>> nodal_fields(const BaseSystem& system, const BaseState& state) {
  const auto jets = system.full_state(state.x, state.p);
  const int nf = system.problem().n_fields();
  std::vector<std::vector<double>> q(nf, std::vector<double>(jets.size()));
  for (size_t i = 0; i < jets.size(); ++i)
    for (int f = 0; f < nf; ++f) q[f][i] = jets[i][f].v;
  return q;
}

std::vector<std::pair<std::string, double>> summarize(const BaseSystem& system, const BaseState& state) {
  const auto q = nodal_fields(system, state);
  const std::vector<double> w(system.grid().w.data(), system.grid().w.data() + system.grid().w.size());
  return system.problem().base_summary(state.p.data(), q, w);
}

}  // namespace nc
