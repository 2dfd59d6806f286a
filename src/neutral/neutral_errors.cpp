#include "neutral/neutral/neutral_errors.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

#include "neutral/core/parallel_cases.hpp"
#include "neutral/core/presentation.hpp"
#include "neutral/stability/long_wave.hpp"

namespace nc {

double check_error(const Grid& grid, double v, double vc, double scale_floor) {
  const double scale = std::max(std::abs(vc), scale_floor);
  return std::max(error_factor(grid) * std::abs(v - vc) / scale, eigenvalue_floor(grid));
}

double PointErrors::largest() const { return std::max({mu, K, omega, speed}); }

NeutralPointChecker::NeutralPointChecker(const PdeProblem& problem, const Grid& grid, std::vector<double> p, int mu_index,
                                         bool on_grid)
    : problem_(problem),
      cache_(std::make_shared<PencilCache>(problem, on_grid ? grid : nc::check_grid(grid), kStrandStates)),
      p_(std::move(p)),
      mu_(mu_index) {}

// One LU of M = L(K) - i omega B on the check grid at the N grid's eigenvalue (within the
// discretisation error of the check grid's): two steps of inverse iteration from a generic
// vector give right and left null vectors to that accuracy, borders enough for the Newton.
void NeutralPointChecker::inverse_iteration_borders(NeutralSystem& ns, const std::vector<double>& p, double omega, double K) {
  const Pencil& P = cache_->class_pencil(p, ns.symmetry()).pencil;
  const Eigen::MatrixXcd M = P.L(K) - cd(0, omega) * P.B.cast<cd>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(M);
  const int n = P.size();
  Eigen::VectorXcd x(n), y(n);
  for (int k = 0; k < n; ++k) x(k) = cd(std::cos(1.7 * k + 0.3), std::sin(0.9 * k + 0.1));
  y = x;
  for (int it = 0; it < 2; ++it) {
    x = lu.solve(x).eval();
    x.normalize();
    y = lu.adjoint().solve(y).eval();
    y.normalize();
  }
  ns.set_borders(x, y);
}

CheckedPoint NeutralPointChecker::finite_k(int branch, Symmetry s, const std::vector<double>& p, double omega, double K) {
  CheckedPoint out;
  auto& ns = systems_[branch];
  bool fresh = false;
  try {
    if (!ns || ns->symmetry() != s) {
      ns = std::make_unique<NeutralSystem>(cache_, p, mu_, s);
      fresh = true;
    }
    for (size_t k = 0; k < p.size(); ++k)
      if (static_cast<int>(k) != mu_) ns->set_parameter(static_cast<int>(k), p[k]);
    if (fresh) inverse_iteration_borders(*ns, p, omega, K);
    // One Newton step from the N grid's point: where it is small (below 1e-6 relative in mu,
    // 1e-5 in K and omega) Newton is deep in its quadratic regime and the step leaves an error
    // of order its square (1e-12), far below the change it measures; the borders become the
    // near-null vectors there. A larger step goes on to the full Newton.
    const Eigen::Vector3d z0(omega, K, p[mu_]);
    const NeutralEvaluation e = ns->evaluate(z0);
    const Eigen::Vector3d dz = ns->jacobian(z0, e).partialPivLu().solve(-e.F);
    if (dz.allFinite() && std::abs(dz(2)) < 1e-6 * std::abs(z0(2)) && std::abs(dz(1)) < 1e-5 * std::abs(K) &&
        std::abs(dz(0)) < 1e-5 * std::max(std::abs(omega), 1e-3)) {
      ns->set_borders(e.phi, e.psi);
      out.converged = true;
      out.omega = z0(0) + dz(0), out.K = z0(1) + dz(1), out.mu = z0(2) + dz(2);
      return out;
    }
    NeutralPoint np = ns->solve(dz.allFinite() ? Eigen::Vector3d(z0 + dz) : z0);
    if (!np.converged && !fresh) {
      // The previous point's borders no longer fit (a long step along the branch): fresh ones.
      inverse_iteration_borders(*ns, p, omega, K);
      np = ns->solve(Eigen::Vector3d(omega, K, p[mu_]));
    }
    out.converged = np.converged;
    out.message = np.message;
    out.mu = np.mu, out.K = np.K, out.omega = np.omega;
  } catch (const std::exception& e) {
    out.converged = false;
    out.message = e.what();
  }
  return out;
}

CheckedPoint NeutralPointChecker::holding(int branch, Symmetry s, const std::vector<double>& p, double omega, double K,
                                          int free) {
  CheckedPoint out;
  try {
    auto& ns = systems_[branch];
    const bool fresh = !ns || ns->symmetry() != s;
    if (fresh) ns = std::make_unique<NeutralSystem>(cache_, p, mu_, s);
    for (size_t k = 0; k < p.size(); ++k)
      if (static_cast<int>(k) != mu_) ns->set_parameter(static_cast<int>(k), p[k]);
    // Newton on (omega, z[free]) until its step is below 1e-10 relative: at least one step,
    // since |g| at the N grid's point can already be below an absolute tolerance while mu is
    // still 1e-6 off (g is small in units of mu where dg/dmu is: Rayleigh-Benard's Ra ~ 1700).
    auto newton = [&](Eigen::Vector3d& z) {
      for (int it = 0; it < 15; ++it) {
        const NeutralEvaluation e = ns->evaluate(z);
        if (!e.F.allFinite()) return false;
        const Eigen::Matrix3d J3 = ns->jacobian(z, e);
        Eigen::Matrix2d J;
        J << J3(0, 0), J3(0, free), J3(1, 0), J3(1, free);
        const Eigen::Vector2d d = J.partialPivLu().solve(-e.F.head<2>());
        if (!d.allFinite()) return false;
        z(0) += d(0);
        z(free) += d(1);
        if (!(z(free) > 0)) return false;
        if (std::abs(d(1)) <= 1e-10 * std::abs(z(free)) && std::abs(d(0)) <= 1e-10 * std::max(1.0, std::abs(z(0)))) {
          ns->set_borders(e.phi, e.psi);
          return true;
        }
      }
      return false;
    };
    Eigen::Vector3d z(omega, K, p[mu_]);
    if (fresh) inverse_iteration_borders(*ns, p, omega, K);
    bool ok = newton(z);
    if (!ok && !fresh) {
      // The previous row's borders no longer fit (a long step along the curve): fresh ones.
      inverse_iteration_borders(*ns, p, omega, K);
      z = Eigen::Vector3d(omega, K, p[mu_]);
      ok = newton(z);
    }
    out.converged = ok;
    out.omega = z(0), out.K = z(1), out.mu = z(2);
    if (!ok) out.message = "Newton at fixed " + std::string(free == 2 ? "wavenumber" : problem_.parameters()[mu_].name) + " did not converge";
  } catch (const std::exception& e) {
    out.message = e.what();
  }
  return out;
}

CheckedPoint NeutralPointChecker::long_wave(int branch, const std::vector<double>& p, double c1, int free) {
  CheckedPoint out;
  const int k = free >= 0 ? free : mu_;
  std::vector<double> q = p;
  double v = p[k], last = HUGE_VAL;
  try {
    Eigen::VectorXcd& q0 = q0_[branch];
    const Eigen::VectorXcd q0_before = q0;
    // A Newton that does not converge must not choose the branch of the next call.
    struct Restore {
      Eigen::VectorXcd& q0;
      const Eigen::VectorXcd& before;
      const bool& done;
      ~Restore() {
        if (!done) q0 = before;
      }
    } restore{q0, q0_before, out.converged};
    if (q0.size() == 0) {
      // The branch of the expansion with the row's kinematic wave speed.
      const auto all = long_wave_branches(cache_->class_pencil(q, Symmetry::Symmetric).pencil, 2);
      double best = HUGE_VAL;
      for (const auto& e : all)
        if (std::abs(e.c1 - c1) < best) best = std::abs(e.c1 - c1), q0 = e.q[0];
    }
    // Newton on a2(v), da2/dv one-sided along the base tangent (as the tracer): from the N
    // grid's root the first step is of the size of the discretisation error. A step below 1e-6
    // relative is the last: the derivative's error (round-off of a2, 5e-3 relative at width 60)
    // leaves 5e-3 of the step, and the quadratic term 1e-12.
    for (int it = 0; it < 12; ++it) {
      q[k] = v;
      const LongWaveExpansion e = long_wave_expansion(cache_->class_pencil(q, Symmetry::Symmetric).pencil, 4, &q0);
      q0 = e.q[0];
      const double h = 1e-7 * std::max(1.0, std::abs(v));
      const LongWaveExpansion eh =
          long_wave_expansion(cache_->moved_class_pencil(q, Symmetry::Symmetric, k, h).pencil, 2, &q0);
      const double d = (eh.a2 - e.a2) / h;
      last = e.a2;
      if (!(std::isfinite(d) && d != 0)) break;
      const double step = -e.a2 / d;
      out.a4 = e.a4;
      if (!(std::abs(step) < 0.5 * std::abs(v))) break;
      v += step;
      if (std::abs(step) <= 1e-6 * std::abs(v)) {
        out.converged = true;
        (free >= 0 ? out.along : out.mu) = v;
        if (free >= 0) out.mu = p[mu_];
        return out;
      }
    }
    std::ostringstream m;
    m << "long-wave neutral point (a2 = 0) did not converge in 12 Newton steps, last a2 = " << last << " at "
      << problem_.parameters()[k].name << " = " << v;
    out.message = m.str();
  } catch (const std::exception& e) {
    out.message = e.what();
  }
  (free >= 0 ? out.along : out.mu) = v;
  return out;
}

namespace {

// The other row of the same branch next to row i (before it if there is one), or -1.
int neighbour(const NeutralCurve& c, int i) {
  if (i > 0 && c.points[i - 1].branch == c.points[i].branch) return i - 1;
  if (i + 1 < static_cast<int>(c.points.size()) && c.points[i + 1].branch == c.points[i].branch) return i + 1;
  return -1;
}

// The row of branch b at along a (exactly, as the tracer records a switch), else the nearest.
int row_at(const NeutralCurve& c, int b, double a) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(c.points.size()); ++i)
    if (c.points[i].branch == b && (best < 0 || std::abs(c.points[i].along - a) < std::abs(c.points[best].along - a)))
      best = i;
  return best;
}

}  // namespace

RowChecker::RowChecker(const PdeProblem& problem, const Grid& grid, std::vector<double> p, const TraceOptions& o)
    : grid_(grid),
      p_(std::move(p)),
      along_name_(o.along),
      mu_name_(o.solve_for),
      along_(trace_plane(problem, o).along),
      mu_(trace_plane(problem, o).mu),
      checker_(problem, grid, p_, mu_) {}

RowCheck RowChecker::row(const CurvePoint& r) {
  std::vector<double> q = p_;
  q[along_] = r.along;
  q[mu_] = r.mu;
  CheckedPoint c = r.long_wave ? checker_.long_wave(r.branch, q, r.speed) : checker_.finite_k(r.branch, r.symmetry, q, r.omega, r.K);
  RowCheck out;
  if (!c.converged && r.long_wave) {
    // A long-wave branch leaves an A -> long-wave switch nearly vertically (60 -> 43 over
    // 0.005 in nubar, figure 6): on the check grid the switch moves in `along`, and at the
    // row's `along` its long-wave curve may have no root near the row at all (figure 6 at
    // N = 32, the row at 0.3039, check N = 48: a2 < 0 at every width from 55 to 90). Its
    // root at the row's mu exists: the curve shifted by d_along there, by -slope d_along in
    // mu at fixed `along` (slope from the neighbouring row, curve_errors).
    const CheckedPoint at_mu = checker_.long_wave(r.branch, q, r.speed, along_);
    if (at_mu.converged) c = at_mu, c.mu = r.mu, out.shift = at_mu.along - r.along;
  }
  if (!c.converged) {
    std::ostringstream m;
    m << "error estimate of the row at " << along_name_ << " = " << r.along << ", " << mu_name_ << " = " << r.mu << " ("
      << (r.long_wave ? "long-wave" : "finite K") << ", class " << symmetry_code(r.symmetry) << ") on the check grid "
      << checker_.check_grid().describe() << ": " << c.message;
    throw SolveError(m.str());
  }
  out.delta = c.mu - r.mu;
  out.a4 = c.a4;
  out.error = check_error(grid_, r.mu, c.mu);
  out.error_K = r.long_wave ? 0.0 : check_error(grid_, r.K, c.K);
  return out;
}

CurveErrors curve_errors(const Grid& grid, const TraceOptions& o, const NeutralCurve& curve, const std::vector<RowCheck>& rows) {
  CurveErrors out;
  const size_t n = curve.points.size();
  if (rows.size() != n) throw std::invalid_argument("curve_errors: one check per row");
  std::vector<double> delta(n), slope(n, 0), a4(n, 0);
  for (size_t i = 0; i < n; ++i) {
    delta[i] = rows[i].delta;
    a4[i] = rows[i].a4;
    out.rows.push_back(rows[i].error);
    out.rows_K.push_back(rows[i].error_K);
    out.largest = std::max(out.largest, out.rows[i]);
  }
  out.check_N = nc::check_grid(grid).N;
  for (size_t i = 0; i < n; ++i) {
    const int j = neighbour(curve, static_cast<int>(i));
    if (j >= 0) slope[i] = (curve.points[j].mu - curve.points[i].mu) / (curve.points[j].along - curve.points[i].along);
    if (std::isfinite(rows[i].shift)) {
      const CurvePoint& r = curve.points[i];
      delta[i] = -slope[i] * rows[i].shift;
      out.rows[i] = check_error(grid, r.mu, r.mu + delta[i]);
      out.largest = std::max(out.largest, out.rows[i]);
    }
  }
  const double f = error_factor(grid), floor = eigenvalue_floor(grid);
  for (const auto& s : curve.switches) {
    const int i = row_at(curve, s.from_branch, s.along), k = row_at(curve, s.to_branch, s.along);
    double d_along = 0, d_mu = 0;
    if (i >= 0 && k >= 0) {
      if (s.long_wave_from && !s.long_wave_to && s.K_to == 0) {
        // The hump leaves K = 0 where a4 = 0 on the long-wave curve: a4's root on the check grid.
        const int j = neighbour(curve, i);
        const double da4 = j >= 0 ? (a4[j] - a4[i]) / (curve.points[j].along - curve.points[i].along) : 0.0;
        if (da4 != 0) d_along = -a4[i] / da4;
        d_mu = delta[i] + slope[i] * d_along;
      } else if (!s.long_wave_from && s.long_wave_to && s.K_from < o.long_wave_K) {
        // A threshold in K, not a crossing: the larger of the two rows' changes.
        d_mu = std::max(std::abs(delta[i]), std::abs(delta[k]));
      } else {
        const double ds = slope[i] - slope[k];
        if (ds != 0) d_along = (delta[k] - delta[i]) / ds;
        d_mu = delta[i] + slope[i] * d_along;
      }
    }
    if (!std::isfinite(d_along) || !std::isfinite(d_mu)) d_along = std::abs(s.along), d_mu = std::abs(s.mu);
    out.switches.push_back(std::max(f * std::abs(d_mu) / std::abs(s.mu), floor));
    out.switches_along.push_back(std::max(f * std::abs(d_along) / std::max(std::abs(s.along), 1e-300), floor));
    out.largest = std::max({out.largest, out.switches.back(), out.switches_along.back()});
  }
  return out;
}

CurveErrors estimate_curve_errors(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                  const TraceOptions& o, const NeutralCurve& curve) {
  const auto t0 = std::chrono::steady_clock::now();
  const size_t n = curve.points.size();
  std::vector<RowCheck> rows(n);
  std::vector<std::exception_ptr> failed(n);  // a throw on a strand's thread, rethrown here
  // The rows are independent but for their warm starts: strand j checks rows j, j + 2, ...,
  // each warm from its own last row (the gradients' rule, boundary_gradient.cpp), so a row's
  // estimate is the same on any number of threads. Each strand stops at its first failure; the
  // first in curve order is reported, as a serial run would.
  const size_t strands = std::min<size_t>(2, n);
  auto strand = [&](size_t first) {
    size_t i = first;
    try {
      RowChecker ch(problem, grid, p, o);
      for (; i < n; i += strands) rows[i] = ch.row(curve.points[i]);
    } catch (...) {
      if (i < n) failed[i] = std::current_exception();
    }
  };
  run_strands(strands, strand);
  for (size_t i = 0; i < n; ++i)
    if (failed[i]) std::rethrow_exception(failed[i]);
  CurveErrors out = curve_errors(grid, o, curve, rows);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<FixedKError> estimate_wavenumber_curve_errors(const PdeProblem& problem, const Grid& grid,
                                                          const std::vector<double>& p, int mu_index,
                                                          const WavenumberCurve& curve) {
  // One branch id for the whole curve: its rows are in order along it, so each row's borders
  // come warm from the previous one.
  NeutralPointChecker ch(problem, grid, p, mu_index);
  std::vector<FixedKError> out;
  for (const auto& pt : curve.points) {
    std::vector<double> q = p;
    q[mu_index] = pt.mu;
    const CheckedPoint at_K = ch.holding(0, curve.symmetry, q, pt.omega, pt.K, 2);
    if (at_K.converged) {
      out.push_back({check_error(grid, pt.mu, at_K.mu), false});
      continue;
    }
    const CheckedPoint at_mu = ch.holding(0, curve.symmetry, q, pt.omega, pt.K, 1);
    if (at_mu.converged) {
      out.push_back({check_error(grid, pt.K, at_mu.K), true});
      continue;
    }
    std::ostringstream m;
    const auto params = problem.parameters();
    m << "error estimate of the row at " << presentation_of(problem).wavenumber << " = " << pt.K << ", " << params[mu_index].name
      << " = " << pt.mu << " on the check grid " << ch.check_grid().describe() << ": " << at_K.message << "; "
      << at_mu.message;
    throw SolveError(m.str());
  }
  return out;
}

PointErrors estimate_point_errors(const PdeProblem& problem, const Grid& grid, const NeutralPoint& np, int mu_index) {
  NeutralPointChecker ch(problem, grid, np.p, mu_index);
  const CheckedPoint c = ch.finite_k(0, np.symmetry, np.p, np.omega, np.K);
  if (!c.converged) {
    std::ostringstream m;
    m << "error estimate of the critical point " << problem.parameters()[mu_index].name << " = " << np.mu << ", K = " << np.K
      << " on the check grid " << ch.check_grid().describe() << ": " << c.message;
    throw SolveError(m.str());
  }
  PointErrors e;
  e.mu = check_error(grid, np.mu, c.mu);
  e.K = check_error(grid, np.K, c.K);
  // A stationary mode (omega = 0 by symmetry, Rayleigh-Benard) has no relative error of its
  // frequency: below 1e-10 (times K for omega) the difference counts as absolute. Before, it
  // was divided by that threshold instead (a relative error of 1e-10): round-off of 1e-15 in a
  // zero frequency read as 4.6e-5, the largest estimate of the Rayleigh-Benard curve at every N.
  const double stationary = 1e-10 * std::max(1.0, std::abs(np.K));
  e.omega = check_error(grid, np.omega, c.omega, std::abs(c.omega) < stationary ? 1.0 : 1e-300);
  e.speed = check_error(grid, np.omega / np.K, c.omega / c.K, std::abs(c.omega / c.K) < 1e-10 ? 1.0 : 1e-300);
  e.mu_check = c.mu;
  e.check_N = ch.check_grid().N;
  return e;
}

}  // namespace nc
