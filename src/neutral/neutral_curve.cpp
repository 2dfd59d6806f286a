#include "neutral/neutral/neutral_curve.hpp"

#include <cmath>
#include <sstream>

#include "neutral/continuation/arclength.hpp"
#include "neutral/neutral/brute_force.hpp"

namespace nc {
namespace {

// The bordered neutral system as LOCA sees it: x = (omega, K, mu), or (omega, mu) at a fixed
// small K for the long-wave condition; parameter `along`.
class NeutralAdapter : public ParametrizedSystem {
 public:
  NeutralAdapter(NeutralSystem& ns, int along, bool long_wave, double K_fixed)
      : ns_(ns), along_(along), long_wave_(long_wave), K_(K_fixed) {}
  int size() const override { return long_wave_ ? 2 : 3; }
  std::vector<std::string> parameter_names() const override {
    std::vector<std::string> n;
    for (const auto& i : ns_.system().problem().parameters()) n.push_back(i.name);
    return n;
  }
  Eigen::Vector3d full(const Eigen::VectorXd& x) const {
    return long_wave_ ? Eigen::Vector3d(x(0), K_, x(1)) : Eigen::Vector3d(x(0), x(1), x(2));
  }
  bool residual(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::VectorXd& f) const override {
    try {
      ns_.set_parameter(along_, p[along_]);
      const NeutralEvaluation e = ns_.evaluate(full(x));
      f.resize(size());
      if (long_wave_) f << e.F(0) / (K_ * K_), e.F(1) / K_;  // Re Omega ~ a2 K^2, Im Omega ~ c1 K
      else f = e.F;
      return f.allFinite();
    } catch (const std::exception&) {
      return false;
    }
  }
  bool jacobian(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::MatrixXd& J) const override {
    try {
      ns_.set_parameter(along_, p[along_]);
      const Eigen::Vector3d z = full(x);
      const NeutralEvaluation e = ns_.evaluate(z);
      const Eigen::Matrix3d J3 = ns_.jacobian(z, e);
      if (long_wave_) {
        J.resize(2, 2);
        J << J3(0, 0) / (K_ * K_), J3(0, 2) / (K_ * K_), J3(1, 0) / K_, J3(1, 2) / K_;
      } else {
        J = J3;
      }
      return J.allFinite();
    } catch (const std::exception&) {
      return false;
    }
  }

 private:
  NeutralSystem& ns_;
  int along_;
  bool long_wave_;
  double K_;
};

struct Branch {
  Symmetry symmetry;
  bool long_wave;
  Eigen::Vector3d z;  // omega, K, mu at the current `along`
};

// The dominant mode just on the stable side of mu: what the safety net sees.
DominantGrowth stable_side_check(const PdeProblem& problem, const Grid& grid, std::vector<double> p,
                                 const TraceOptions& o, double along, double mu) {
  p[o.along] = along;
  p[o.mu] = mu * (1.0 - o.stable_side);
  return dominant_growth(problem, grid, p, o.K_grid);
}

// Starts a branch on a given mode (class, K) at `along`, from parameters p near the boundary:
// eigenvectors for the borders, then bordered Newton (or the long-wave system).
Branch start_on_mode(const PdeProblem& problem, const Grid& grid, std::vector<double> p, const TraceOptions& o,
                     double along, Symmetry s, double K0, bool long_wave, NeutralSystem*& ns_out,
                     std::vector<std::unique_ptr<NeutralSystem>>& systems) {
  p[o.along] = along;
  Branch b;
  b.symmetry = s;
  b.long_wave = long_wave || K0 < o.long_wave_K;
  if (b.long_wave) K0 = o.long_wave_probe;
  const StabilityPoint pt(problem, grid, p);
  const auto raw = pt.dispersion().raw(K0, s, true);
  const Eigenpair* e = &nearest_eigenpair(raw, least_stable(pt.dispersion(), K0, &s).omega);
  systems.push_back(std::make_unique<NeutralSystem>(problem, grid, p, o.mu, s));
  NeutralSystem& ns = *systems.back();
  ns.set_borders(e->right, e->left);
  ns_out = &ns;
  b.z = Eigen::Vector3d(e->omega.imag(), K0, p[o.mu]);
  if (b.long_wave) {
    NeutralAdapter lw(ns, o.along, true, K0);
    Eigen::VectorXd x(2);
    x << b.z(0), b.z(2);
    const NewtonResult r = solve_newton(lw, x, p, NewtonOptions{1e-10, 1e-7, 30});
    if (!r.converged) throw std::runtime_error("long-wave neutral point: " + r.message);
    b.z = lw.full(x);
  } else {
    const NeutralPoint np = ns.solve(b.z);
    if (!np.converged) throw std::runtime_error("neutral point at " + std::to_string(along) + ": " + np.message);
    b.z = Eigen::Vector3d(np.omega, np.K, np.mu);
  }
  return b;
}

// The first branch: the boundary by coarse bisection on the dominant growth (Newton makes it
// exact), then the dominant mode just on the unstable side.
Branch start_branch(const PdeProblem& problem, const Grid& grid, std::vector<double> p, const TraceOptions& o,
                    double along, NeutralSystem*& ns_out, std::vector<std::unique_ptr<NeutralSystem>>& systems) {
  p[o.along] = along;
  const double mu_c = critical_by_bisection(problem, grid, p, o.mu, o.mu_min, o.mu_max, o.K_grid, 1e-2);
  p[o.mu] = mu_c * (1.0 + 1e-2);
  const DominantGrowth d = dominant_growth(problem, grid, p, o.K_grid);
  p[o.mu] = mu_c;
  return start_on_mode(problem, grid, p, o, along, d.mode.symmetry, d.mode.K, !d.refined, ns_out, systems);
}

}  // namespace

NeutralCurve trace_neutral_curve(const PdeProblem& problem, const Grid& grid, std::vector<double> p,
                                 const TraceOptions& o) {
  NeutralCurve curve;
  std::vector<std::unique_ptr<NeutralSystem>> systems;
  NeutralSystem* ns = nullptr;
  const double dir = o.to > o.from ? 1.0 : -1.0;
  double along = o.from;
  int branch_id = 0;
  Branch br;
  try {
    br = start_branch(problem, grid, p, o, along, ns, systems);
  } catch (const std::exception& e) {
    curve.message = std::string("no starting point: ") + e.what();
    return curve;
  }
  auto push = [&](double a, const Eigen::Vector3d& z) {
    curve.points.push_back({a, z(2), z(1), z(0), br.symmetry, branch_id, br.long_wave});
  };
  push(along, br.z);
  while (dir * (o.to - along) > 1e-12) {
    const double end = dir > 0 ? std::min(o.to, along + o.chunk) : std::max(o.to, along - o.chunk);
    NeutralAdapter adapter(*ns, o.along, br.long_wave, br.z(1));
    Eigen::VectorXd x0 = br.long_wave ? Eigen::VectorXd(Eigen::Vector2d(br.z(0), br.z(2))) : Eigen::VectorXd(br.z);
    std::vector<double> pa = ns->parameters();
    pa[o.along] = along;
    ArclengthOptions ao;
    ao.parameter = problem.parameters()[o.along].name;
    ao.start = along;
    ao.stop = end;
    ao.initial_step = std::min(o.max_step, std::abs(end - along)) / 2;
    ao.max_step = o.max_step;
    ao.min_step = 1e-7;
    ao.tolerance = br.long_wave ? 1e-7 : 1e-9;  // the long-wave rows are scaled by 1/K^2
    ao.on_accept = [&](double a, const Eigen::VectorXd& x) {
      ns->set_parameter(o.along, a);
      const NeutralEvaluation e = ns->evaluate(adapter.full(x));
      ns->set_borders(e.phi, e.psi);
    };
    const ArclengthResult r = continue_arclength(adapter, x0, pa, ao);
    if (!r.finished) {
      curve.message = "tracing stopped: " + r.message;
      return curve;
    }
    const size_t first_new = curve.points.size();
    for (size_t i = 1; i < r.points.size(); ++i) push(r.points[i].value, adapter.full(r.points[i].x));
    const CurvePoint last = curve.points.back();
    if (o.progress) {
      std::ostringstream m;
      m << "  " << problem.parameters()[o.along].name << " = " << last.along << ": " << problem.parameters()[o.mu].name
        << " = " << last.mu << ", K = " << last.K << ", " << symmetry_code(br.symmetry) << (br.long_wave ? " long-wave" : "");
      o.progress(m.str());
    }
    // Safety net at the chunk end: is anything unstable just on the stable side?
    ++curve.safety_checks;
    const DominantGrowth check = stable_side_check(problem, grid, ns->parameters(), o, last.along, last.mu);
    const bool regular_goes_long = !br.long_wave && last.K < o.long_wave_K;
    if (check.mode.growth() <= 0 && !regular_goes_long) {
      along = last.along;
      br.z = Eigen::Vector3d(last.omega, last.K, last.mu);
      continue;
    }
    // Locate the switch by bisection between the chunk's start and end; `found` is the mode
    // the safety net saw unstable at the upper end of the bracket.
    double lo = along, hi = last.along;
    DominantGrowth found = check;
    CurvePoint at_hi = last;
    auto mu_at = [&](double a) {  // the traced branch at `a`, interpolated between the chunk's points
      for (size_t i = first_new; i < curve.points.size(); ++i) {
        const CurvePoint &p0 = curve.points[i - 1], &p1 = curve.points[i];
        if ((a - p0.along) * (a - p1.along) <= 0 && p1.along != p0.along) {
          const double t = (a - p0.along) / (p1.along - p0.along);
          CurvePoint q = p0;
          q.along = a;
          q.mu = p0.mu + t * (p1.mu - p0.mu);
          q.K = p0.K + t * (p1.K - p0.K);
          q.omega = p0.omega + t * (p1.omega - p0.omega);
          return q;
        }
      }
      return curve.points.back();
    };
    if (regular_goes_long) {
      for (size_t i = first_new; i < curve.points.size(); ++i)
        if (curve.points[i].K < o.long_wave_K) {
          hi = curve.points[i].along;
          at_hi = curve.points[i];
          break;
        }
      found.mode.symmetry = br.symmetry;
      found.mode.K = o.long_wave_probe;
      found.refined = false;
    } else {
      while (std::abs(hi - lo) > o.switch_tolerance) {
        const double mid = 0.5 * (lo + hi);
        const CurvePoint near = mu_at(mid);
        ns->set_parameter(o.along, mid);
        const NeutralPoint np = ns->solve(Eigen::Vector3d(near.omega, near.K, near.mu));
        if (!np.converged) {
          curve.message = "locating a branch switch: the traced branch's neutral point at " +
                          problem.parameters()[o.along].name + " = " + std::to_string(mid) + ": " + np.message;
          return curve;
        }
        CurvePoint here = near;
        here.along = mid;
        here.mu = np.mu, here.K = np.K, here.omega = np.omega;
        ++curve.safety_checks;
        const DominantGrowth c = stable_side_check(problem, grid, ns->parameters(), o, mid, here.mu);
        if (c.mode.growth() > 0) hi = mid, found = c, at_hi = here;
        else lo = mid;
      }
    }
    // Truncate the traced branch at the switch and start the new one there, on the mode found.
    while (curve.points.size() > first_new && dir * (curve.points.back().along - hi) >= 0) curve.points.pop_back();
    curve.points.push_back(at_hi);
    const CurvePoint from = at_hi;
    BranchSwitch sw;
    sw.from_branch = branch_id;
    sw.from_symmetry = br.symmetry;
    sw.K_from = from.K;
    sw.long_wave_from = br.long_wave;
    double a_switch = from.along;
    Branch next;
    NeutralSystem* old_ns = ns;
    try {
      std::vector<double> pn = ns->parameters();
      pn[o.mu] = from.mu;
      next = start_on_mode(problem, grid, pn, o, a_switch, found.mode.symmetry, found.mode.K, !found.refined, ns, systems);
    } catch (const std::exception& e) {
      curve.message = "branch switch near " + std::to_string(a_switch) + ": " + e.what();
      return curve;
    }
    // The codimension-2 point: both branches neutral at the same (along, mu). Secant in
    // `along` on mu_old - mu_new, each mu from its own bordered Newton (warm), from the
    // bisection's bracket; the bisection alone is biased by the safety net's stable-side offset.
    if (!br.long_wave && !next.long_wave) {
      Eigen::Vector3d z_old(from.omega, from.K, from.mu), z_new = next.z;
      auto gap = [&](double a, Eigen::Vector3d& zo, Eigen::Vector3d& zn, bool& ok) {
        old_ns->set_parameter(o.along, a);
        ns->set_parameter(o.along, a);
        const NeutralPoint po = old_ns->solve(zo), pn2 = ns->solve(zn);
        ok = po.converged && pn2.converged;
        if (ok) zo = Eigen::Vector3d(po.omega, po.K, po.mu), zn = Eigen::Vector3d(pn2.omega, pn2.K, pn2.mu);
        return zo(2) - zn(2);
      };
      bool ok = true;
      double a1 = a_switch, a0 = lo;
      Eigen::Vector3d zo0 = z_old, zn0 = z_new;
      double g1 = gap(a1, z_old, z_new, ok), g0 = ok ? gap(a0, zo0, zn0, ok) : 0;
      for (int it = 0; ok && it < 20 && std::abs(g1) > 1e-10 * std::abs(z_old(2)); ++it) {
        const double a2 = a1 - g1 * (a1 - a0) / (g1 - g0);
        a0 = a1, g0 = g1;
        a1 = a2;
        g1 = gap(a1, z_old, z_new, ok);
      }
      if (ok && std::abs(g1) <= 1e-8 * std::abs(z_old(2))) {
        curve.points.back() = {a1, z_old(2), z_old(1), z_old(0), br.symmetry, branch_id, br.long_wave};
        while (curve.points.size() > first_new && dir * (curve.points[curve.points.size() - 2].along - a1) > 0)
          curve.points.erase(curve.points.end() - 2);
        sw.K_from = z_old(1);
        next.z = z_new;
        a_switch = a1;
      } else {
        old_ns->set_parameter(o.along, a_switch);
        ns->set_parameter(o.along, a_switch);
      }
    }
    br = next;
    ++branch_id;
    sw.along = a_switch;
    sw.mu = br.z(2);
    sw.to_branch = branch_id;
    sw.to_symmetry = br.symmetry;
    sw.K_to = br.z(1);
    sw.long_wave_to = br.long_wave;
    curve.switches.push_back(sw);
    if (o.progress) {
      std::ostringstream m;
      m << "  branch switch at " << problem.parameters()[o.along].name << " = " << a_switch << ": "
        << symmetry_code(sw.from_symmetry) << (sw.long_wave_from ? " long-wave" : "") << " K = " << sw.K_from << " -> "
        << symmetry_code(sw.to_symmetry) << (sw.long_wave_to ? " long-wave" : "") << " K = " << sw.K_to;
      o.progress(m.str());
    }
    along = a_switch;
    push(along, br.z);
  }
  curve.complete = true;
  return curve;
}

}  // namespace nc
