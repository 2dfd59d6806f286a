#include "tracer.hpp"


#include "neutral/core/parallel_cases.hpp"
#include "neutral/core/work_counters.hpp"

namespace nc::tracing {

namespace {
// Whether the least stable modes found at two scanned K may be two different modes: a mode on
// one side only, or phase speeds -Im(Omega) / K more than 2% apart. Conservative: a mode whose
// speed changes faster than that also has the K between them scanned.
bool speed_jumps(const Mode& a, double ga, const Mode& b, double gb) {
  if (std::isfinite(ga) != std::isfinite(gb)) return true;
  if (!std::isfinite(ga)) return false;
  const double ca = a.speed(), cb = b.speed();
  return std::abs(ca - cb) > 0.02 * std::max(std::abs(ca), std::abs(cb));
}
}  // namespace

std::vector<FollowedMode> Tracer::humps_on(const Grid& g, const std::vector<double>& p, bool* any_mode) {
  // Screening spectra: every hump found is refined on the fine grid's pencil below.
  const StabilityPoint pt(problem_, g, p, true, true);
  const DispersionRelation& d = pt.dispersion();
  const auto& Ks = o_.K_grid;
  const size_t n = Ks.size();
  // The two classes on the two cores: each its own spectra over the K grid (the dispersion
  // relation is read-only here).
  struct ClassScan {
    std::vector<Mode> best;
    std::vector<double> gr;
    std::vector<size_t> scanned;  // the K indices computed, ascending
    Mode unresolved;
  };
  ClassScan scans[2];
  auto scan = [&](int c) {
    const Symmetry s = c ? Symmetry::Antisymmetric : Symmetry::Symmetric;
    ClassScan& sc = scans[c];
    sc.best.resize(n);
    sc.gr.assign(n, -HUGE_VAL);
    sc.unresolved.omega = cd(-HUGE_VAL, 0);
    std::vector<bool> done(n, false);
    auto at = [&](size_t k) {
      if (done[k]) return;
      done[k] = true;
      const auto m = d.modes(Ks[k], s, 1, false, &sc.unresolved);
      if (!m.empty()) sc.best[k] = m[0], sc.gr[k] = m[0].growth();
    };
    // Every other K first, then both neighbours of each local maximum among those (a hump
    // that spans four grid K is then found at the same K as by the whole grid), and the K
    // between two where the least stable mode may change (speed_jumps). Figure 6's audits:
    // the same humps as the whole grid at every audit, from 21 to 33 of its 40 K a class.
    std::vector<size_t> coarse;
    for (size_t k = 0; k < n; k += 2) coarse.push_back(k);
    if (coarse.back() != n - 1) coarse.push_back(n - 1);
    for (size_t k : coarse) at(k);
    for (size_t j = 1; j < coarse.size(); ++j) {
      const size_t k = coarse[j], h = coarse[j - 1];
      const bool last = j + 1 == coarse.size();
      if (sc.gr[k] >= sc.gr[h] && (last || sc.gr[k] >= sc.gr[coarse[j + 1]])) {
        if (k > 0) at(k - 1);
        if (k + 1 < n) at(k + 1);
      }
      // The least stable mode changes between two scanned K (its speed jumps, or a mode
      // appears): the envelope may have a maximum between them however narrow.
      if (k == h + 2 && !done[h + 1] && speed_jumps(sc.best[h], sc.gr[h], sc.best[k], sc.gr[k])) at(h + 1);
    }
    for (size_t k = 0; k < n; ++k)
      if (done[k]) sc.scanned.push_back(k);
  };
  // --threads 1 (case_threads): one thread, e.g. one rank per core under mpirun.
  run_strands(2, [&](size_t c) { scan(static_cast<int>(c)); });
  std::vector<std::pair<Symmetry, Mode>> found;
  Mode unresolved;
  unresolved.omega = cd(-HUGE_VAL, 0);
  double top = -HUGE_VAL;
  if (any_mode) *any_mode = false;
  for (int c = 0; c < 2; ++c) {
    const Symmetry s = c ? Symmetry::Antisymmetric : Symmetry::Symmetric;
    const auto& gr = scans[c].gr;
    if (scans[c].unresolved.growth() > unresolved.growth()) unresolved = scans[c].unresolved;
    for (size_t k = 0; k < n; ++k) top = std::max(top, gr[k]);
    if (any_mode && top > -HUGE_VAL) *any_mode = true;
    // Maxima among the K scanned, in order (the others were never computed).
    const auto& e = scans[c].scanned;
    const size_t m = e.size();
    for (size_t j = 0; j < m; ++j) {
      const size_t k = e[j];
      if (!std::isfinite(gr[k])) continue;
      const bool interior = j > 0 && j + 1 < m && gr[k] >= gr[e[j - 1]] && gr[k] >= gr[e[j + 1]];
      const bool high_end = j + 1 == m && m > 1 && gr[k] > gr[e[j - 1]];
      if (interior || high_end) found.push_back({s, scans[c].best[k]});
    }
  }
  // A growing physical mode that no check proves spurious and that grows faster than every
  // resolved one would change the answer: the point is unresolved on this grid, not stable.
  if (unresolved.growth() > 0 && unresolved.growth() > top) throw unresolved_mode_error(unresolved, g, top);
  ++curve_.safety_checks;
  // Each hump on the fine grid: the eigenpair nearest the scan's, then its maximum over K.
  std::vector<FollowedMode> out;
  for (const auto& [s, m] : found) {
    const ClassPencil& cp = cache_->class_pencil(p, s);
    Eigenpair e;
    if (!nearest_eigenpair(cp.pencil, m.K, m.omega, e)) continue;
    FollowedMode f;
    f.symmetry = s;
    f.K = m.K;
    f.omega = e.omega;
    f.right = e.right;
    f.left = e.left;
    const FollowResult r = follow_to_maximum(cp.pencil, f, 1e-10, 30, o_.long_wave_K);
    curve_.competitor_solves += r.solves;
    if (!r.converged) continue;  // its maximum left for K -> 0: the long-wave competitor's
    bool dup = false;
    for (const auto& q : out) dup = dup || (q.symmetry == s && std::abs(q.K - f.K) < 1e-4 * f.K);
    if (!dup) out.push_back(f);
  }
  return out;
}

std::vector<FollowedMode> Tracer::humps(const std::vector<double>& p) {
  // The first row's audit scans where the first point's last scan did (just below it): the
  // same spectra, so the same humps.
  if (p == last_scan_.first) return last_scan_.second;
  const PhaseClock clock(curve_.scan_cpu);
  auto scanned = [&] {
    try {
      bool any_mode = false;
      auto h = humps_on(audit_grid_, p, &any_mode);
      if (!h.empty() || any_mode) return h;
      // nothing resolved at the coarse resolution (a wide channel): the fine grid decides
    } catch (const SolveError&) {
      // unresolved at the coarse resolution: the fine grid decides
    }
    return humps_on(grid_, p);
  };
  last_scan_ = {p, scanned()};
  return last_scan_.second;
}

std::vector<Competitor> Tracer::competitors(const std::vector<FollowedMode>& found, const std::vector<double>& p) {
  std::vector<Competitor> out;
  for (const auto& f : found) out.push_back(finite_competitor(f));
  try {
    out.push_back(long_wave_competitor(p));
  } catch (const std::exception&) {
    // no mass mode (no conserved quantity, or not resolved): no long-wave competitor
  }
  return out;
}

Competitor Tracer::long_wave_competitor(const std::vector<double>& p) {
  const PhaseClock clock(curve_.scan_cpu);
  Competitor c;
  c.kind = Kind::LongWave;
  c.mode.symmetry = Symmetry::Symmetric;
  // The mass mode among the resolved modes at a small K (the resolution check rejects the
  // grid's own Omega(0) = 0 modes): its eigenvector chooses the expansion's branch.
  const StabilityPoint pt(problem_, grid_, p, true);
  const double K = 1e-3;
  const auto modes = pt.dispersion().modes(K, Symmetry::Symmetric, 8);
  const Mode* mass = nullptr;
  for (const auto& m : modes)
    if (!mass || std::abs(m.omega) < std::abs(mass->omega)) mass = &m;
  if (!mass || std::abs(mass->omega) > 1e3 * K) throw SolveError("no mass mode (Omega -> 0 as K -> 0) among the resolved symmetric modes");
  Eigenpair e;
  if (!nearest_eigenpair(pt.dispersion().pencil(Symmetry::Symmetric).pencil, K, mass->omega, e))
    throw SolveError("no mass mode at K = 0.001");
  c.lw.q0 = e.right;
  c.value = c.lw.expand(cache_->class_pencil(p, Symmetry::Symmetric).pencil).a2;
  return c;
}

// A hump followed across a long step (LOCA's steps move the width by up to a half) was lost
// and, kept stale, never warned again (figure 6 from nubar 0.23, N = 48: the A hump near
// K = 4.9, lost in one step from 0.2388 to 0.2471; in shorter ones it is found unstable at
// 0.2471, and the S -> A switch at 0.2451 with it). Where one step loses it, the straight
// segment in the parameters from where it was last known is walked in steps halved down to
// 1/64 of it.
bool Tracer::evaluate(Competitor& c, const std::vector<double>& p) {
  if (evaluate_once(c, p)) return true;
  if (c.p.size() != p.size()) return false;
  const std::vector<double> from = c.p;
  Competitor d = c;
  double t = 0, h = 0.5;
  while (t < 1) {
    if (h < 1.0 / 64) return false;
    const double s = std::min(1.0, t + h);
    std::vector<double> q = from;
    for (size_t k = 0; k < q.size(); ++k) q[k] += s * (p[k] - from[k]);
    if (s == 1) q = p;
    Competitor e = d;
    bool ok = false;
    try {
      ok = evaluate_once(e, q);
    } catch (const SolveError&) {
      // no base state there: as lost, a shorter step
    }
    if (!ok) {
      h *= 0.5;
      continue;
    }
    d = e, t = s;
  }
  c = d;
  return true;
}

bool Tracer::evaluate_once(Competitor& c, const std::vector<double>& p) {
  const PhaseClock clock(curve_.competitor_cpu);
  const ClassPencil& cp = cache_->class_pencil(p, c.mode.symmetry);
  if (c.kind == Kind::LongWave) {
    try {
      LongWaveExpansion e;
      LongWaveState s;
      if (!s.expand_from(c.lw, cp.pencil, e) || !std::isfinite(e.a2)) return false;
      c.lw = s;
      c.value = e.a2;
      c.p = p;
      return true;
    } catch (const std::exception&) {
      return false;
    }
  }
  // A maximum that moves by half its K in one step is another hump (the followed one has
  // merged into it or died): lost, not moved, and not followed further.
  auto follow = [&](FollowedMode& m) {
    const FollowResult r = follow_to_maximum(cp.pencil, m, 1e-10, 30, o_.long_wave_K, 1.5, true);
    curve_.competitor_solves += r.solves;
    return r;
  };
  FollowedMode m = c.mode;
  FollowResult r = follow(m);
  if (!r.converged && !r.left_window && r.message.find("long-wave") == std::string::npos) {
    // The warm eigenvectors were too far (a long step): the eigenpair nearest the last
    // eigenvalue at the last K from one dense solve, then the same Newton.
    Eigenpair e;
    if (!nearest_eigenpair(cp.pencil, c.mode.K, c.mode.omega, e)) return false;
    m = c.mode;
    m.omega = e.omega;
    m.right = e.right;
    m.left = e.left;
    r = follow(m);
  }
  if (!r.converged || std::abs(std::log(m.K / c.mode.K)) > std::log(1.5)) return false;
  c.mode = m;
  c.value = m.growth();
  c.p = p;
  return true;
}

// The checks at an accepted point (along a, neutral at z). Competitors: one unstable there
// ends the run; of several, the one whose growth crossed zero first between the last row and
// this one (linear in `along`). True if the trace stops there (crossing_, cross_along_,
// cross_z_ set); otherwise the point is the next row.
// A competitor whose growth is far below zero is not followed at every row: it is looked at
// again once the trace has gone half the distance its growth, changing at its last rate, would
// need to reach zero, and at least every quarter chunk. On figure 6 three quarters of the
// evaluations were of humps at growth -0.3 to -30 whose sign could not change for many rows.
bool Tracer::due(const Competitor& c, double along) const {
  if (c.kind != Kind::FiniteK || !std::isfinite(c.seen_at) || !std::isfinite(c.rate) || c.value >= 0) return true;
  // Every competitor at a chunk end, where an audit may follow: a crossing it would find there
  // is cheaper solved from the rows than restarted from a snapshot.
  const double k = (along - o_.from) / o_.chunk;
  if (std::abs(k - std::round(k)) < 1e-9 || std::abs(along - o_.to) < 1e-12) return true;
  const double gap = std::abs(along - c.seen_at);
  return gap >= 0.25 * o_.chunk || 2 * gap * c.rate >= -c.value;
}

bool Tracer::jumped(const Competitor& seen, const Competitor& now, double along) const {
  if (!std::isfinite(seen.rate) || curve_.points.empty() || std::abs(curve_.points.back().along - seen.seen_at) < 1e-12) return false;
  return std::abs(now.value - seen.value) > 4 * seen.rate * std::abs(along - seen.seen_at) + 0.05 * (1 + std::abs(seen.value));
}

bool Tracer::follow_over_skipped_rows(Competitor& c, const std::vector<double>& p) {
  if (!std::isfinite(c.seen_at)) return false;
  Competitor w = c;
  size_t i = first_row_after(c.seen_at);
  if (i == curve_.points.size()) return false;
  for (; i < curve_.points.size(); ++i)
    if (!evaluate(w, at(curve_.points[i].along, curve_.points[i].mu))) return false;
  if (!evaluate(w, p)) return false;
  c = w;
  return true;
}

size_t Tracer::first_row_after(double along) const {
  const double dir = o_.to > o_.from ? 1.0 : -1.0;
  size_t i = curve_.points.size();
  while (i > 0 && dir * (curve_.points[i - 1].along - along) > 1e-12) --i;
  return i;
}

bool Tracer::crossed_while_skipped(size_t j, const Competitor& last_seen) {
  const size_t i = first_row_after(last_seen.seen_at);
  if (i == curve_.points.size()) return false;  // no row skipped it
  // Rows i .. end skipped it: follow it along them to the first where it is unstable.
  Competitor w = last_seen;
  for (size_t r = i; r < curve_.points.size(); ++r) {
    const CurvePoint q = curve_.points[r];
    Competitor trial = w;
    if (!evaluate(trial, at(q.along, q.mu))) return false;  // the crossing is then taken where it was seen
    trial.seen_at = q.along;
    if (trial.value <= 0) {
      w = trial;
      continue;
    }
    if (r == 0) return false;
    // Back to the row before r (its snapshot: the last one holding r rows), j as it was there.
    size_t s = snapshots_.size();
    while (s > 0 && snapshots_[s - 1].rows > r) --s;
    if (s == 0 || snapshots_[s - 1].rows != r) return false;
    restore(s - 1);
    int k = -1;
    for (size_t m = 0; m < comps_.size(); ++m)
      if (comps_[m].kind == Kind::FiniteK && same_hump(comps_[m].mode.symmetry, comps_[m].mode.K, w.mode.symmetry, w.mode.K)) k = static_cast<int>(m);
    if (k < 0) {
      comps_.push_back(w);
      k = static_cast<int>(comps_.size()) - 1;
    }
    comps_[k] = w;
    at_last_row_ = comps_;
    comps_[k] = trial;
    crossing_ = k;
    cross_along_ = q.along;
    cross_z_ = Eigen::Vector3d(q.omega, q.K, q.mu);
    std::ostringstream m;
    m << "  the " << symmetry_code(w.mode.symmetry) << " competitor at K = " << w.mode.K << " turned unstable at "
      << along_name() << " = " << q.along << ", a row that did not evaluate it: back to " << along_name() << " = " << along_;
    say(m.str());
    return true;
  }
  at_last_row_[j] = w;  // the crossing lies after the last row: j as it was there
  return false;
}

}  // namespace nc::tracing
