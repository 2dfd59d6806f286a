#include "neutral/neutral/wavenumber_curve.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "neutral/continuation/arclength.hpp"
#include "neutral/core/presentation.hpp"

namespace nc {
namespace {

// The bordered neutral system at a fixed wavenumber as LOCA sees it: x = (omega, ln mu); the
// parameters are the problem's followed by K, under the problem's name for it.
class FixedWavenumberAdapter : public ParametrizedSystem {
 public:
  explicit FixedWavenumberAdapter(NeutralSystem& ns) : ns_(ns) {
    const PdeProblem& problem = ns.system().problem();
    for (const auto& i : problem.parameters()) names_.push_back(i.name);
    K_name_ = presentation_of(problem).wavenumber;
    while (std::find(names_.begin(), names_.end(), K_name_) != names_.end()) K_name_ += "_";
    names_.push_back(K_name_);
  }
  int size() const override { return 2; }
  std::vector<std::string> parameter_names() const override { return names_; }
  const std::string& K_name() const { return K_name_; }
  // x = (omega, ln mu).
  static Eigen::VectorXd to_x(double omega, double mu) { return Eigen::Vector2d(omega, std::log(mu)); }
  static double omega(const Eigen::VectorXd& x) { return x(0); }
  static double mu(const Eigen::VectorXd& x) { return std::exp(x(1)); }
  static Eigen::Vector3d full(const Eigen::VectorXd& x, double K) { return {omega(x), K, mu(x)}; }
  bool residual(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::VectorXd& f) const override {
    try {
      f = ns_.evaluate(full(x, p.back())).F.head<2>();
      return f.allFinite();
    } catch (const std::exception&) {
      return false;  // mu outside its range, or the base state failed: LOCA cuts the step
    }
  }
  bool jacobian(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd& J) const override {
    try {
      const Eigen::Vector3d z = full(x, p.back());
      const Eigen::Matrix3d J3 = ns_.jacobian(z, ns_.evaluate(z));
      J.resize(2, 2);
      J << J3(0, 0), J3(0, 2) * z(2), J3(1, 0), J3(1, 2) * z(2);  // d/d ln mu = mu d/dmu
      return J.allFinite();
    } catch (const std::exception&) {
      return false;
    }
  }

 private:
  NeutralSystem& ns_;
  std::vector<std::string> names_;
  std::string K_name_;
};

std::string describe_end(const std::vector<ContinuationPoint>& run) {
  std::ostringstream m;
  const auto& x = run.back();
  m << "K = " << x.value << ", mu = " << std::exp(x.x(1)) << " after " << run.size() - 1 << " steps";
  return m.str();
}

// Newton on (omega, z[free]) with the third of (omega, K, mu) held: free = 1 (K, at fixed mu)
// or 2 (mu, at fixed K). Borders as they are; on success z is the neutral point. Converged when
// the step is below 1e-10 relative, after at least one: |g| below an absolute 1e-10 is no test
// where g is small in units of mu (Rayleigh-Benard's Ra ~ 1700: |g| < 1e-10 left rows 4e-8
// off in Ra, an error that does not fall with N and that the rows' estimates, re-converged
// this way on the check grid, measured as theirs).
bool solve_holding(NeutralSystem& ns, Eigen::Vector3d& z, int free) {
  for (int it = 0; it < 15; ++it) {
    const NeutralEvaluation e = ns.evaluate(z);
    if (!e.F.allFinite()) return false;
    const Eigen::Matrix3d J3 = ns.jacobian(z, e);
    Eigen::Matrix2d J;
    J << J3(0, 0), J3(0, free), J3(1, 0), J3(1, free);
    const Eigen::Vector2d d = J.partialPivLu().solve(-e.F.head<2>());
    if (!d.allFinite()) return false;
    z(0) += d(0);
    z(free) += d(1);
    if (!(z(free) > 0)) return false;
    if (std::abs(d(1)) <= 1e-10 * std::abs(z(free)) && std::abs(d(0)) <= 1e-10 * std::max(1.0, std::abs(z(0)))) {
      ns.set_borders(e.phi, e.psi);
      return true;
    }
  }
  return false;
}

// LOCA's steps are close to uniform in K away from folds, so where mu runs away (the upper
// branch just past the nose of a tongue) consecutive points lie far apart. Such a gap is
// filled by natural continuation in whichever of K and ln mu changes more across it (the
// curve is monotone in that one inside the gap): Newton holding it, warm-started from the
// previous point with the secant slope. A gap whose filling fails is left as it is.
std::vector<WavenumberCurvePoint> fill_gaps(NeutralSystem& ns, const std::vector<WavenumberCurvePoint>& in, double h) {
  std::vector<WavenumberCurvePoint> out;
  for (size_t i = 0; i < in.size(); ++i) {
    out.push_back(in[i]);
    if (i + 1 == in.size()) break;
    const WavenumberCurvePoint &a = in[i], &b = in[i + 1];
    const double dK = b.K - a.K, dl = std::log(b.mu / a.mu);
    const double dist = std::hypot(dK, dl);
    if (dist <= 2 * h) continue;
    const int n = static_cast<int>(std::ceil(dist / h));
    const bool hold_mu = std::abs(dl) >= std::abs(dK);
    Eigen::Vector3d z(a.omega, a.K, a.mu);
    ns.set_borders(ns.evaluate(z).phi, ns.evaluate(z).psi);
    std::vector<WavenumberCurvePoint> added;
    Eigen::Vector3d prev = z;
    bool ok = true;
    for (int j = 1; j < n && ok; ++j) {
      Eigen::Vector3d guess = z + (z - prev);  // secant
      if (j == 1) guess = z + Eigen::Vector3d((b.omega - a.omega) / n, dK / n, 0);
      if (hold_mu) guess(2) = a.mu * std::exp(dl * j / n);
      else guess(1) = a.K + dK * j / n;
      if (j == 1 && hold_mu) guess(1) = a.K;  // from the point itself: the branch, not a chord
      Eigen::Vector3d trial = guess;
      ok = solve_holding(ns, trial, hold_mu ? 1 : 2);
      if (ok) {
        prev = z;
        z = trial;
        added.push_back({z(1), z(2), z(0), a.lower});
      }
    }
    if (ok) out.insert(out.end(), added.begin(), added.end());
  }
  return out;
}

}  // namespace

WavenumberCurve trace_wavenumber_curve(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                       const WavenumberCurveOptions& o) {
  WavenumberCurve curve;
  const int mu = problem.param_index(o.solve_for);  // resolved once: the solves index p
  // The first point: the eigenpair of the least stable mode at (p, K) as borders, then Newton
  // on (omega, ln mu) at that K.
  const StabilityPoint pt(problem, grid, p);
  const Mode m = least_stable(pt.dispersion(), o.K, o.only);
  curve.symmetry = m.symmetry;
  const auto raw = pt.dispersion().raw(o.K, m.symmetry, true);
  const Eigenpair& e = nearest_eigenpair(raw, m.omega);
  NeutralSystem ns(problem, grid, p, mu, m.symmetry);
  ns.set_borders(e.right, e.left);
  FixedWavenumberAdapter adapter(ns);
  std::vector<double> pa = p;
  pa.push_back(o.K);
  Eigen::VectorXd x0 = FixedWavenumberAdapter::to_x(e.omega.imag(), p[mu]);
  const NewtonResult start = solve_newton(adapter, x0, pa, NewtonOptions{1e-10, 1e-7, 30});
  if (!start.converged) {
    curve.message = "no neutral point at " + adapter.K_name() + " = " + std::to_string(o.K) + ": " + start.message;
    return curve;
  }
  const NeutralEvaluation at_start = ns.evaluate(adapter.full(x0, o.K));

  // Both ways from there, each run from the first point's borders.
  std::vector<ContinuationPoint> runs[2];
  for (int r = 0; r < 2; ++r) {
    ns.set_borders(at_start.phi, at_start.psi);
    ArclengthOptions ao;
    ao.parameter = adapter.K_name();
    ao.start = o.K;
    ao.stop = r == 0 ? o.K_min : o.K_max;
    ao.lower = o.K_min;
    ao.upper = o.K_max;
    ao.initial_step = std::min(o.max_step, 0.01);
    ao.max_step = o.max_step;
    ao.min_step = 1e-8;
    ao.max_steps = o.max_steps;
    ao.tolerance = 1e-10;
    ao.scale_arclength = false;  // omega, ln mu and K are all of order one
    ao.on_accept = [&](double K, const Eigen::VectorXd& x) {
      const NeutralEvaluation ev = ns.evaluate(adapter.full(x, K));
      ns.set_borders(ev.phi, ev.psi);
    };
    ao.stop_when = [&](double, const Eigen::VectorXd& x) { return adapter.mu(x) > o.mu_max; };
    const ArclengthResult res = continue_arclength(adapter, x0, pa, ao);
    if (!res.finished) {
      curve.message = std::string(r == 0 ? "towards smaller " : "towards larger ") + adapter.K_name() + ": " + res.message;
      return curve;
    }
    runs[r] = res.points;
    if (o.progress)
      o.progress(std::string("  traced towards ") + (r == 0 ? "smaller " : "larger ") + adapter.K_name() + " to " +
                 describe_end(res.points) + (res.stopped_early ? " (mu_max passed)" : ""));
  }
  for (auto it = runs[0].rbegin(); it != runs[0].rend(); ++it)
    curve.points.push_back({it->value, adapter.mu(it->x), adapter.omega(it->x), true});
  for (size_t i = 1; i < runs[1].size(); ++i)
    curve.points.push_back({runs[1][i].value, adapter.mu(runs[1][i].x), adapter.omega(runs[1][i].x), true});

  // The Stepper reports its last point twice.
  curve.points.erase(std::unique(curve.points.begin(), curve.points.end(),
                                 [](const WavenumberCurvePoint& a, const WavenumberCurvePoint& b) {
                                   return a.K == b.K && a.mu == b.mu;
                                 }),
                     curve.points.end());
  // LOCA accepts a step at its round-off test (|F| < 1e-6 with a negligible update): each
  // point is polished by Newton at its K to |F| < 1e-10 where that is reached.
  for (auto& pt : curve.points) {
    Eigen::Vector3d z(pt.omega, pt.K, pt.mu);
    const NeutralEvaluation e = ns.evaluate(z);
    ns.set_borders(e.phi, e.psi);
    if (solve_holding(ns, z, 2)) pt.omega = z(0), pt.mu = z(2);
  }
  curve.points = fill_gaps(ns, curve.points, o.max_step);
  const auto& pts = curve.points;
  curve.minimum = 0;
  for (size_t i = 0; i < pts.size(); ++i)
    if (pts[i].mu < pts[curve.minimum].mu) curve.minimum = static_cast<int>(i);
  for (size_t i = curve.minimum + 1; i < pts.size(); ++i) curve.points[i].lower = false;
  for (size_t i = 1; i + 1 < pts.size(); ++i)
    if ((pts[i].K - pts[i - 1].K) * (pts[i + 1].K - pts[i].K) < 0) curve.folds.push_back(static_cast<int>(i));

  // The critical point: the traced minimum refined with Re dOmega/dK = 0 added.
  std::vector<double> pm = ns.parameters();
  pm[mu] = pts[curve.minimum].mu;
  curve.critical = solve_critical_point(problem, grid, pm, mu, pts[curve.minimum].K, &curve.symmetry);
  if (!curve.critical.converged) {
    curve.message = "refining the traced minimum: " + curve.critical.message;
    return curve;
  }
  curve.complete = true;
  return curve;
}

}  // namespace nc
