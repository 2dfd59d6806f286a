#include "tracer.hpp"

#include "neutral/core/parallel_cases.hpp"
#include "neutral/core/work_counters.hpp"

namespace nc::tracing {

bool Tracer::neutral_point(Branch& b, double along, Eigen::Vector3d& z, std::string* why) {
  if (b.kind == Kind::FiniteK) {
    b.ns->set_parameter(plane_.along, along);
    const NeutralPoint np = b.ns->solve(z);
    if (!np.converged) {
      if (!np.residuals.empty()) curve_.last_residual = np.residuals.back();
      if (why) *why = np.message;
      return false;
    }
    z = Eigen::Vector3d(np.omega, np.K, np.mu);
    return true;
  }
  // Secant slopes from the last row's first (expansions only), the exact derivative where
  // none is known yet or where the secant Newton fails (a switch's steep start).
  const LongWaveState start = b.lw;
  for (const bool secant : {true, false}) {
    if (!secant) b.lw = start;
    LongWaveAdapter lw(*cache_, at(along, z(2)), plane_.along, plane_.mu, b.lw, secant);
    // Iterates within half of the guess's mu, as the finite-K Newton's steps: a step beyond is
    // refused before any base state is solved there (the line search halves it). Unguarded, a
    // step in ln mu went to width 3e-14 (e_w = 1, e_p = 0.93, N = 40, nubar 0.315) and the
    // cache then warm-started every later state from the base state solved there.
    lw.set_trust(along, z(2), 0);
    Eigen::VectorXd x = lw.reduced(z);
    // |F| <= 1e-9: F is a2 scaled to unit slope in ln mu, so mu is within 1e-9 relative of the
    // a2 = 0 root (the contract is 1e-8). a2's round-off is 1e-10 to 5e-10 of F on figure 6's
    // rows: at 1e-10 the last one or two iterations of a row only bounced in that noise.
    const NewtonResult r = solve_newton(lw, x, at(along, z(2)), NewtonOptions{1e-9, 1e-8, 30});
    if (r.converged) {
      z = lw.full(x);
      return true;
    }
    curve_.last_residual = r.residual;
    if (why) *why = "long-wave neutral point (a2 = 0): " + r.message + (lw.last_refusal().empty() ? "" : " (" + lw.last_refusal() + ")");
    if (!lw.secant()) break;
  }
  return false;
}

Branch Tracer::promote(const Competitor& c, double along, const Eigen::Vector3d& guess) {
  Branch b;
  b.kind = c.kind;
  b.symmetry = c.mode.symmetry;
  if (c.kind == Kind::LongWave) {
    b.lw = c.lw;
    b.lw.step = NAN;  // a new stretch of this branch
    b.z = Eigen::Vector3d(0, 0, guess(2));
    return b;
  }
  b.ns = std::make_unique<NeutralSystem>(cache_, at(along, guess(2)), plane_.mu, b.symmetry);
  b.ns->set_borders(c.mode.right, c.mode.left);
  b.z = guess;
  return b;
}

Competitor Tracer::demote(const Branch& b) const {
  Competitor c;
  c.kind = b.kind;
  c.mode.symmetry = b.symmetry;
  c.value = 0;
  if (b.long_wave()) {
    c.lw = b.lw;
    return c;
  }
  c.mode.K = b.z(1);
  c.mode.omega = cd(0, b.z(0));
  c.mode.right = b.ns->right_border();
  c.mode.left = b.ns->left_border();
  return c;
}

void Tracer::first_point() {
  along_ = o_.from;
  double mu = o_.mu_max;
  std::vector<FollowedMode> found;
  for (;;) {
    try {
      found = humps(at(along_, mu));
      break;
    } catch (const SolveError& e) {
      // The widest channel may need a resolution the boundary itself does not: look narrower.
      if (mu * 0.8 < o_.mu_min) throw;
      mu *= 0.8;
    }
  }
  comps_ = competitors(found, at(along_, mu));
  auto any_unstable = [&] {
    for (const auto& c : comps_)
      if (c.value > 0) return true;
    return false;
  };
  if (!any_unstable() && !march_at(mu)) return;  // stable below mu over the whole range: no rows
  std::vector<Competitor> upper;
  double mu_hi = mu;
  for (;;) {
    upper = comps_;
    mu_hi = mu;
    mu *= 0.85;
    if (mu < o_.mu_min) {
      std::ostringstream m;
      m << "still unstable at " << mu_name() << " = " << mu_hi << " (" << along_name() << " = " << along_ << "): lower mu_min";
      throw SolveError(m.str());
    }
    const auto p = at(along_, mu);
    std::vector<Competitor> kept;
    bool lost = false;
    for (auto& c : comps_) {
      if (evaluate(c, p) || follow_down(c, mu_hi, mu)) kept.push_back(c);
      else lost = lost || c.kind == Kind::FiniteK;
    }
    if (lost) {
      // A hump not followed across the step (it moved or merged): the humps here, by a scan.
      std::vector<Competitor> rescanned;
      for (const auto& c : kept)
        if (c.kind == Kind::LongWave) rescanned.push_back(c);
      for (const auto& f : humps(p)) rescanned.push_back(finite_competitor(f));
      kept = rescanned;
    }
    comps_ = kept;
    if (!any_unstable()) break;
  }
  // Root of each competitor unstable at mu_hi, in [mu, mu_hi]; the smallest is the boundary.
  double best = HUGE_VAL;
  int best_j = -1;
  Branch best_branch;
  for (size_t j = 0; j < upper.size(); ++j) {
    if (upper[j].value <= 0) continue;
    Branch b;
    if (root_below(upper[j], mu_hi, mu, b) && b.z(2) < best) best = b.z(2), best_j = static_cast<int>(j), best_branch = std::move(b);
  }
  if (best_j < 0) throw SolveError("no competitor's neutral point converged between " + mu_name() + " = " +
                                   std::to_string(mu) + " and " + std::to_string(mu_hi));
  // The others at the boundary point, each followed down from mu_hi in steps of at most 4%.
  std::vector<Competitor> rest;
  for (size_t j = 0; j < upper.size(); ++j) {
    if (static_cast<int>(j) == best_j) continue;
    Competitor c = upper[j];
    if (follow_down(c, mu_hi, best)) rest.push_back(c);
  }
  // A hump born between mu_max and the boundary and never scanned, unstable just below it,
  // has its own root lower (seen: e_p = 0.9, N = 48, nubar 0.24: the A root at 35.05 with an
  // S hump near K = 0.56 unstable at 35.0, born below 36.8 where the descent had no scan).
  // The scan on the stable side finds every hump there; an unstable one is rooted, and the
  // smallest root wins, until the scan finds none.
  for (int pass = 0;; ++pass) {
    const double below = best * (1.0 - o_.stable_side);
    std::vector<Competitor> born;
    for (const auto& f : humps(at(along_, below))) {
      if (best_branch.kind == Kind::FiniteK && same_hump(best_branch.symmetry, best_branch.z(1), f.symmetry, f.K)) continue;
      if (!(f.growth() > 0)) continue;
      // Unstable below the boundary: a competitor at this hump, if any, was lost or stale.
      for (size_t k = rest.size(); k-- > 0;)
        if (rest[k].kind == Kind::FiniteK && same_hump(rest[k].mode.symmetry, rest[k].mode.K, f.symmetry, f.K)) rest.erase(rest.begin() + k);
      born.push_back(finite_competitor(f));
    }
    if (born.empty()) break;
    if (pass == 3) throw SolveError("the first boundary point keeps moving down as scans find new unstable humps");
    double lowest = HUGE_VAL;
    Branch lowest_branch;
    for (const auto& c : born) {
      Branch b;
      if (root_below(c, below, mu, b) && b.z(2) < lowest) lowest = b.z(2), lowest_branch = std::move(b);
    }
    if (!(lowest < best)) break;  // no root converged below: the scan's humps are the traced one's
    // The old best becomes a competitor at the new point, with the others.
    Competitor old = demote(best_branch);
    if (follow_down(old, best, lowest)) rest.push_back(old);
    for (auto& c : rest)
      if (c.kind == Kind::FiniteK) follow_down(c, best, lowest);
    best = lowest;
    best_branch = std::move(lowest_branch);
  }
  br_ = std::move(best_branch);
  comps_ = rest;
  row(along_, br_.z);
}

// The first point. Every hump of a dense scan at (from, mu_max) and the long-wave mass mode
// become competitors; all are followed down in mu (15% a step, shared base states) until every
// one is stable; each that was unstable at the step above has its own critical mu there (its
// followed growth's root, then its bordered Newton), and the smallest is the boundary.
bool Tracer::follow_down(Competitor& c, double from, double to) {
  Competitor d = c;
  double m = from, step = 0.04 * from;
  while (m > to) {
    Competitor e = d;
    const double next = std::max(to, m - step);
    if (evaluate(e, at(along_, next))) d = e, m = next;
    else if ((step *= 0.5) < 1e-4 * from) return false;
  }
  c = d;
  return true;
}

bool Tracer::root_below(Competitor c, double hi, double floor, Branch& b) {
  // Followed down from hi in steps of at most 4% (halved where it is not followed) until it
  // is stable: its own bracket; then Illinois on its followed growth, then its bordered Newton.
  double fhi = c.value, lo = hi, flo = fhi, step = 0.04 * hi;
  while (flo > 0 && lo > floor && step > 1e-4 * hi) {
    Competitor d = c;
    const double next = std::max(floor, lo - step);
    if (!evaluate(d, at(along_, next))) {
      step *= 0.5;
      continue;
    }
    hi = lo, fhi = flo, c = d;
    lo = next, flo = d.value;
  }
  if (!(flo <= 0)) return false;
  IllinoisBracket br{lo, hi, flo, fhi};
  for (int it = 0; it < 40 && br.hi - br.lo > 1e-4 * br.hi; ++it) {
    const double m = br.next();
    if (!evaluate(c, at(along_, m))) break;
    br.update(m, c.value);
  }
  const double guess_mu = br.lo - br.flo * (br.hi - br.lo) / (br.fhi - br.flo);
  if (!evaluate(c, at(along_, guess_mu))) return false;
  Eigen::Vector3d z(c.mode.omega.imag(), c.mode.K, guess_mu);
  b = promote(c, along_, z);
  if (!neutral_point(b, along_, z)) return false;
  b.z = z;
  return true;
}

}  // namespace nc::tracing
