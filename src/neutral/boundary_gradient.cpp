#include "neutral/neutral/boundary_gradient.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <sstream>

#include "neutral/core/parallel_cases.hpp"
#include "neutral/stability/dispersion.hpp"
#include "neutral/stability/long_wave.hpp"
#include "neutral/stability/spectrum.hpp"

namespace nc {

std::vector<int> gradient_parameters(const PdeProblem& problem) {
  std::vector<int> out;
  const auto info = problem.parameters();
  for (size_t k = 0; k < info.size(); ++k)
    if (info[k].role == ParamRole::Material || info[k].role == ParamRole::Wall) out.push_back(static_cast<int>(k));
  return out;
}

Eigen::VectorXcd apply_operator(const BaseSystem& system, const Eigen::VectorXd& x, const std::vector<double>& p0,
                                cd Omega, double K, const Eigen::VectorXcd& v, int first_node) {
  const PdeProblem& problem = system.problem();
  const Grid& g = system.grid();
  const int n = g.n_nodes(), nf = problem.n_fields();
  const auto base = system.full_state(x, p0);
  const std::vector<double> pu = system.with_unknowns(x, p0);
  const std::vector<Fad> p(pu.begin(), pu.end());
  // The same wall-row placement as linearize's variant 0.
  std::vector<int> wall_source(nf, -1);
  const std::vector<int> slots = problem.wall_rows();
  const std::vector<int> target = problem.wall_row_variants().at(0);
  for (size_t k = 0; k < slots.size(); ++k) wall_source[target[k]] = slots[k];
  // Per field: v, dv/dY, d2v/dY2 (the perturbation's X-dependence exp(i K X) gives d/dX = i K).
  std::vector<Eigen::VectorXcd> d0(nf), d1(nf), d2(nf);
  for (int f = 0; f < nf; ++f) {
    d0[f] = v.segment(f * n, n);
    const Eigen::VectorXd re = d0[f].real(), im = d0[f].imag();
    d1[f] = (g.D1 * re).cast<cd>() + cd(0, 1) * (g.D1 * im).cast<cd>();
    d2[f] = (g.D2 * re).cast<cd>() + cd(0, 1) * (g.D2 * im).cast<cd>();
  }
  // Two AD directions: the real and the imaginary part of the perturbation.
  auto jet = [](double value, cd d) {
    Fad a(2, value);
    a.fastAccessDx(0) = d.real();
    a.fastAccessDx(1) = d.imag();
    return a;
  };
  const cd iK(0, K);
  Eigen::VectorXcd out = Eigen::VectorXcd::Zero(nf * n);
  std::vector<Jet<Fad>> q(nf);
  std::vector<Fad> qt(nf), r(nf), rw(nf);
  for (int i = first_node; i < n; ++i) {
    for (int f = 0; f < nf; ++f) {
      const Jet<double>& b = base[i][f];
      const cd a = d0[f](i), ay = d1[f](i), ayy = d2[f](i);
      q[f] = Jet<Fad>(jet(b.v, a), jet(0.0, iK * a), jet(b.y, ay), jet(0.0, -K * K * a), jet(0.0, iK * ay), jet(b.yy, ayy));
      qt[f] = jet(0.0, Omega * a);
    }
    problem.interior(p.data(), g.y(i), q.data(), qt.data(), r.data());
    const bool at_wall = (i == 0 || i == g.N);
    if (at_wall) problem.wall(i == 0 ? -1 : +1, p.data(), q.data(), rw.data());
    for (int row = 0; row < nf; ++row) {
      const bool bc = at_wall && wall_source[row] >= 0;
      const Fad& res = bc ? rw[wall_source[row]] : r[row];
      out(row * n + i) = cd(res.dx(0), res.dx(1));
    }
  }
  return out;
}

namespace {

std::string point_text(const PdeProblem& problem, const std::vector<double>& p) {
  std::ostringstream s;
  s.precision(10);
  const auto info = problem.parameters();
  bool first = true;
  for (size_t k = 0; k < info.size(); ++k) {
    if (!info[k].user_set()) continue;
    s << (first ? "" : ", ") << info[k].name << " = " << p[k];
    first = false;
  }
  return s.str();
}

// The step of a central difference at parameter value v: `relative` times the value, and no
// less than `relative` itself (parameters of order one, e.g. restitution coefficients).
double step(double v, double relative) { return relative * std::max(1.0, std::abs(v)); }

// d/ds [psi^H M(s) phi] along the base tangent in parameter k, M(s) = L(K) - Omega B at
// (x0 + s t, p + s e_k): Richardson on central differences with steps h and h/2 of the
// matrix-free M phi, h = 3e-4 relative. Measured on dwidth/de_p (the most curved direction):
// at the A point (nubar 0.28, width 55.8, N = 48) h = 1e-2 is 2.5e-4 off, 1e-3 2e-8 and 1e-4
// agrees with 1e-3 to 2e-8 (the O(h^4) remainder); at the S point (nubar 0.15) 1e-3 and 1e-4
// agree to 1e-10 (round-off is not yet visible at 1e-4).
cd derivative_along_tangent(PencilCache& cache, const std::vector<double>& p, int k, cd Omega, double K,
                            const Eigen::VectorXcd& phi_full, const Eigen::VectorXcd& psi_rows) {
  const Eigen::VectorXd t = cache.tangent(p, k);
  const BaseState& st = cache.at(p).state;
  const BaseSystem& sys = cache.system();
  const int first = class_first_node(sys.problem(), sys.grid().N);
  auto value = [&](double h) {
    std::vector<double> q = st.p;
    q[k] += h;
    return psi_rows.dot(apply_operator(sys, st.x + h * t, q, Omega, K, phi_full, first));
  };
  const double h = step(st.p[k], 3e-4);
  const cd d1 = (value(h) - value(-h)) / (2 * h);
  const cd d2 = (value(h / 2) - value(-h / 2)) / h;
  return (4.0 * d2 - d1) / 3.0;
}

// Borders of ns from the eigenpair of its class pencil at (K, mu) nearest i omega: at a neutral
// point i omega is the eigenvalue itself, so shift-invert from one LU settles in a step or two
// (a QZ with both eigenvectors cost as much as the rest of a finite-K row); the QZ only where it
// does not (nearest_eigenpair). The borders need only be near the null vectors: the gradient
// does not depend on their scale (g_omega and g_p share it).
void set_borders_from_spectrum(NeutralSystem& ns, double omega, double K, double mu) {
  const Pencil& P = ns.cache().class_pencil(ns.parameters_at(mu), ns.symmetry()).pencil;
  Eigenpair e;
  if (!nearest_eigenpair(P, K, cd(0, omega), e))
    throw SolveError("boundary gradient: no finite eigenvalue at " + point_text(ns.cache().problem(), ns.parameters_at(mu)));
  ns.set_borders(e.right, e.left);
}

}  // namespace

BoundaryGradient critical_point_gradient(const PdeProblem& problem, const Grid& grid, const NeutralPoint& np, int mu,
                                         const std::vector<int>& parameters) {
  NeutralSystem ns(std::make_shared<PencilCache>(problem, grid), np.p, mu, np.symmetry);
  set_borders_from_spectrum(ns, np.omega, np.K, np.mu);
  return finite_k_gradient(ns, Eigen::Vector3d(np.omega, np.K, np.mu), parameters);
}

BoundaryGradient finite_k_gradient(NeutralSystem& ns, const Eigen::Vector3d& z, const std::vector<int>& parameters) {
  BoundaryGradient out;
  out.parameters = parameters;
  const PdeProblem& problem = ns.cache().problem();
  const NeutralPoint np = ns.solve(z, 1e-10, 8);
  if (!np.converged) {
    out.residual = np.residuals.empty() ? HUGE_VAL : np.residuals.back();
    out.message = "neutral point at " + point_text(problem, ns.parameters_at(z(2))) + " not re-solved: " + np.message;
    return out;
  }
  const std::vector<double> p = ns.parameters_at(np.mu);
  const ClassPencil& cp = ns.cache().class_pencil(p, ns.symmetry());
  const NeutralEvaluation e = ns.evaluate_at(cp.pencil, np.omega, np.K);
  out.residual = e.F.lpNorm<Eigen::Infinity>();
  const cd Omega(0, np.omega);
  const Eigen::VectorXcd phi_full = cp.expand.cast<cd>() * e.phi;
  const Eigen::VectorXcd psi_rows = cp.restrict_rows.transpose().cast<cd>() * e.psi;
  auto g_of = [&](int k) { return -derivative_along_tangent(ns.cache(), p, k, Omega, np.K, phi_full, psi_rows); };
  const cd g_omega = cd(0, 1) * e.psi.dot(cp.pencil.B * e.phi);
  const cd g_mu = g_of(ns.mu_index());
  Eigen::Matrix2d A;
  A << g_omega.real(), g_mu.real(), g_omega.imag(), g_mu.imag();
  const Eigen::PartialPivLU<Eigen::Matrix2d> lu(A);
  for (int k : parameters) {
    const cd g_p = g_of(k);
    const Eigen::Vector2d d = lu.solve(Eigen::Vector2d(-g_p.real(), -g_p.imag()));
    out.dmu_dp.push_back(d(1));
  }
  for (double d : out.dmu_dp)
    if (!std::isfinite(d)) {
      out.dmu_dp.clear();
      out.message = "non-finite gradient at " + point_text(problem, p) + " (singular neutral system: g_omega, g_mu parallel)";
      return out;
    }
  out.converged = true;
  return out;
}

BoundaryGradient long_wave_gradient(PencilCache& cache, const std::vector<double>& p, int mu, Symmetry s,
                                    const std::vector<int>& parameters, Eigen::VectorXcd& q0) {
  BoundaryGradient out;
  out.parameters = parameters;
  const PdeProblem& problem = cache.problem();
  try {
    const Pencil& P = cache.class_pencil(p, s).pencil;
    // p is a neutral point of its branch: the branch whose a2 vanishes there, not the one
    // nearest q0 from an earlier row (wrong where two branches' w1 cross, LongWaveBranch).
    const LongWaveSeries series(P, 2, q0.size() ? &q0 : nullptr, 0, LongWaveBranch::Neutral);
    q0 = series.expansion().q[0];
    out.residual = std::abs(series.expansion().a2);
    // da2 along the base tangent in mu and in every parameter: exact (second-order AD for the
    // pencils' derivatives, forward mode through the expansion with its one LU).
    std::vector<int> ks = {mu};
    ks.insert(ks.end(), parameters.begin(), parameters.end());
    const std::vector<Pencil> dP = cache.class_pencil_derivatives(p, s, ks);
    std::vector<double> da2;
    for (const Pencil& d : dP) da2.push_back(series.derivative(d).at(2).real());
    for (size_t j = 1; j < da2.size(); ++j) out.dmu_dp.push_back(-da2[j] / da2[0]);
  } catch (const std::exception& ex) {
    out.dmu_dp.clear();
    std::ostringstream m;
    m << "long-wave gradient at " << point_text(problem, p) << ": " << ex.what();
    if (out.residual > 0) m << " (|a2| there " << out.residual << ")";
    out.message = m.str();
    return out;
  }
  for (double d : out.dmu_dp)
    if (!std::isfinite(d)) {
      out.dmu_dp.clear();
      out.message = "non-finite long-wave gradient at " + point_text(problem, p) + " (da2/dmu = 0)";
      return out;
    }
  out.converged = true;
  return out;
}

GradientStrand::GradientStrand(const PdeProblem& problem, const Grid& grid, std::vector<double> p, int along, int mu,
                               std::vector<int> parameters, const BaseState& seed)
    : cache_(std::make_shared<PencilCache>(problem, grid, kStrandStates)),
      p_(std::move(p)),
      along_(along),
      mu_(mu),
      parameters_(std::move(parameters)) {
  cache_->insert(seed);
}

BoundaryGradient GradientStrand::row(const CurvePoint& r) {
  std::vector<double> q = p_;
  q[along_] = r.along;
  q[mu_] = r.mu;
  if (r.long_wave) return long_wave_gradient(*cache_, q, mu_, r.symmetry, parameters_, mass_modes_[r.branch]);
  auto& ns = systems_[r.branch];
  if (!ns) {
    // The branch's first row: borders from the eigenpair of its pencil at the row's Omega.
    ns = std::make_unique<NeutralSystem>(cache_, q, mu_, r.symmetry);
    set_borders_from_spectrum(*ns, r.omega, r.K, r.mu);
  }
  ns->set_parameter(along_, r.along);
  return finite_k_gradient(*ns, Eigen::Vector3d(r.omega, r.K, r.mu), parameters_);
}

BaseState gradient_seed(const PdeProblem& problem, const Grid& grid, std::vector<double> p, int along, int mu,
                        const CurvePoint& first) {
  p[along] = first.along;
  p[mu] = first.mu;
  check_admissible(problem, p);
  return solve_base_state(BaseSystem(problem, grid), p);
}

// The rows are independent but for their warm starts, so they are taken in kStrands strands,
// strand j the rows j, j + kStrands, ..., each warm from its own last row: the strands share
// the work whatever its mix of cheap finite-K and dearer long-wave rows; each starts warm from
// the first row's base state (one cold solve) and pays one border eigenpair per branch. The
// strands are fixed, not the threads' number: a row's numbers depend on the strand it is in
// (its warm start: the base state and borders it was polished from, round-off), so they are
// the same on any number of threads, as the files of a run must be (parallel_cases.hpp). The
// strands run on two threads unless case_threads() is 1.
constexpr size_t kStrands = 2;

std::vector<BoundaryGradient> curve_gradients(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                              int along, int mu, const NeutralCurve& curve,
                                              const std::vector<int>& parameters) {
  const size_t n = curve.points.size();
  const size_t strands = std::min(kStrands, n);
  std::vector<BoundaryGradient> out(n);
  std::vector<std::exception_ptr> failed(n);
  if (n == 0) return out;
  // The first row's base state, solved cold once: every strand starts warm from it.
  const BaseState seed = gradient_seed(problem, grid, p, along, mu, curve.points[0]);
  // Each strand stops at its first failure (the rows after it left empty).
  auto strand = [&](size_t j) {
    GradientStrand g(problem, grid, p, along, mu, parameters, seed);
    for (size_t i = j; i < n; i += strands) {
      try {
        out[i] = g.row(curve.points[i]);
      } catch (...) {
        failed[i] = std::current_exception();
        return;
      }
    }
  };
  run_strands(strands, strand);
  // The first row in curve order that failed, as a serial run would report it.
  for (size_t i = 0; i < n; ++i) {
    if (failed[i]) std::rethrow_exception(failed[i]);
    if (!out[i].converged) throw SolveError("boundary gradient: " + out[i].message);
  }
  return out;
}

SwitchGradient switch_gradient(const BoundaryGradient& from, const BoundaryGradient& to) {
  SwitchGradient s;
  const double slope = from.dmu_dp.at(0) - to.dmu_dp.at(0);
  for (size_t k = 1; k < from.dmu_dp.size(); ++k) {
    const double da = -(from.dmu_dp[k] - to.dmu_dp.at(k)) / slope;
    s.dalong_dp.push_back(da);
    s.dmu_dp.push_back(from.dmu_dp[k] + from.dmu_dp[0] * da);
  }
  return s;
}

}  // namespace nc
