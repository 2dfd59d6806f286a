#include "tracer.hpp"

#include "neutral/core/parallel_cases.hpp"
#include "neutral/core/work_counters.hpp"

namespace nc::tracing {

// The codimension-2 point between the traced branch (neutral at z0 at a0 with competitor j
// stable, at z1 at a1 with j unstable) and competitor j: Illinois regula falsi in `along` on
// gap = mu_traced - mu_j, each from its own bordered Newton.
bool Tracer::switch_between(double a0, const Eigen::Vector3d& z0, double a1, const Eigen::Vector3d& z1, int j, bool born) {
  Competitor c = comps_[j];
  Branch nb = promote(c, a1, Eigen::Vector3d(c.mode.omega.imag(), c.mode.K, z1(2)));
  const bool to_long = c.kind == Kind::LongWave;
  // A finite-K branch whose optimal K went to 0 joins the long-wave branch where it left:
  // solve the long-wave neutral point at the last accepted row.
  if (br_.kind == Kind::FiniteK && to_long && z1(1) < o_.long_wave_K) {
    Eigen::Vector3d zn(0, 0, z0(2));
    std::string why;
    if (!neutral_point(nb, a0, zn, &why)) {
      curve_.message = "switch to the long-wave branch at " + along_name() + " = " + std::to_string(a0) + ": " + why;
      return false;
    }
    nb.z = zn;
    cross_along_ = a0;
    cross_z_ = z0;
  } else {
    // v(a) = competitor j's growth at the traced branch's neutral point at a: negative at a0,
    // positive at a1, and zero exactly at the codimension-2 point (both neutral at one
    // (along, mu), each at its optimal K). Illinois regula falsi, each v from the traced
    // branch's bordered Newton (warm) and the competitor's followed maximum.
    // A hump born between the rows (audit: active from where it was found stable) has no
    // state at a0: the bracket starts where it does, on the chord.
    if (!born && std::isfinite(c.active_from) && (a1 - a0) * (c.active_from - a0) > 0 && (a1 - a0) * (a1 - c.active_from) > 0) {
      const double t = (c.active_from - a0) / (a1 - a0);
      return switch_between(c.active_from, z0 + t * (z1 - z0), a1, z1, j, true);
    }
    const std::string side_a0 = std::to_string(a0);
    double lo = a0, hi = a1, vlo = -1, vhi = c.value;
    // The competitor as it was at the row a0 (followed from there to a1 by accept_row): each
    // evaluation below starts from the state at the nearer end of the bracket, and from the
    // other if that fails (followed back from a1, a hump whose maximum moved fast was lost).
    Competitor c_lo = at_last_row_.size() == comps_.size() ? at_last_row_[j] : comps_[j], c_hi = comps_[j];
    {
      Competitor d = c_lo;
      Eigen::Vector3d zt = z0;
      std::string why;
      if (!neutral_point(br_, a0, zt, &why)) {
        curve_.message = "branch switch after " + along_name() + " = " + side_a0 + ": the traced branch: " + why;
        return false;
      }
      if (!evaluate(d, at(a0, zt(2)))) {
        std::ostringstream m;
        m << "branch switch after " << along_name() << " = " << side_a0 << ": the " << symmetry_code(d.mode.symmetry)
          << (d.kind == Kind::LongWave ? " long-wave" : "") << " competitor unstable at " << a1 << " (K = " << d.mode.K
          << ") is not followed back to " << side_a0 << " (its maximum moved or was lost)";
        curve_.message = m.str();
        return false;
      }
      vlo = d.value;
      c_lo = d;
    }
    if (!(vlo <= 0 && vhi > 0)) {
      std::ostringstream m;
      m << "branch switch between " << along_name() << " = " << a0 << " and " << a1 << ": the competitor's growth "
        << vlo << ", " << vhi << " does not change sign there";
      curve_.message = m.str();
      return false;
    }
    Eigen::Vector3d tl = z0, th = z1, ts = z1;
    double as = a1;
    std::string why;
    IllinoisBracket br{lo, hi, vlo, vhi};
    for (int it = 0; it < 80; ++it) {
      const double m = br.next();
      Eigen::Vector3d tm = tl + br.fraction(m) * (th - tl);
      const bool near_lo = br.fraction(m) < 0.5;
      Competitor d = near_lo ? c_lo : c_hi;
      if (!neutral_point(br_, m, tm, &why)) {
        curve_.message = "branch switch at " + along_name() + " = " + std::to_string(m) + ": the traced branch: " + why;
        return false;
      }
      if (!evaluate(d, at(m, tm(2))) && !(d = near_lo ? c_hi : c_lo, evaluate(d, at(m, tm(2))))) {
        curve_.message = "branch switch at " + along_name() + " = " + std::to_string(m) + ": the competitor is lost there";
        return false;
      }
      c = d;
      as = m, ts = tm;
      if (std::abs(d.value) <= 1e-12 || br.hi - br.lo <= 1e-14 * std::max(1.0, std::abs(m))) break;
      if (br.update(m, d.value)) th = tm, c_hi = d;
      else tl = tm, c_lo = d;
    }
    // The new branch's neutral point there: the competitor's (omega, K) at the traced mu,
    // polished by its own bordered Newton.
    Eigen::Vector3d zn(0, 0, ts(2));
    if (!nb.long_wave()) {
      nb.ns->set_borders(c.mode.right, c.mode.left);
      zn = Eigen::Vector3d(c.mode.omega.imag(), c.mode.K, ts(2));
    } else {
      nb.lw = c.lw;
    }
    if (!neutral_point(nb, as, zn, &why)) {
      curve_.message = "branch switch at " + along_name() + " = " + std::to_string(as) + ": the new branch: " + why;
      return false;
    }
    cross_along_ = as;
    cross_z_ = ts;
    nb.z = zn;
  }
  // Record: the old branch's last row at the switch, the switch, the new branch's first row.
  while (!curve_.points.empty() && curve_.points.back().branch == branch_id_ &&
         (o_.to - o_.from) * (curve_.points.back().along - cross_along_) > 0)
    curve_.points.pop_back();
  row(cross_along_, cross_z_);
  BranchSwitch sw;
  sw.along = cross_along_;
  sw.from_branch = branch_id_;
  sw.from_symmetry = br_.symmetry;
  sw.K_from = cross_z_(1);
  sw.long_wave_from = br_.long_wave();
  br_.z = cross_z_;
  Competitor old = demote(br_);
  comps_.erase(comps_.begin() + j);
  comps_.push_back(old);
  br_ = std::move(nb);
  ++branch_id_;
  sw.mu = br_.z(2);
  sw.to_branch = branch_id_;
  sw.to_symmetry = br_.symmetry;
  sw.K_to = br_.z(1);
  sw.long_wave_to = br_.long_wave();
  curve_.switches.push_back(sw);
  std::ostringstream m;
  m << "  branch switch at " << along_name() << " = " << sw.along << ": " << symmetry_code(sw.from_symmetry)
    << (sw.long_wave_from ? " long-wave" : "") << " K = " << sw.K_from << " -> " << symmetry_code(sw.to_symmetry)
    << (sw.long_wave_to ? " long-wave" : "") << " K = " << sw.K_to << ", " << mu_name() << " = " << sw.mu
    << " (not yet audited)";
  say(m.str());
  along_ = cross_along_;
  row(along_, br_.z);
  // Competitors at the new point.
  const auto p = at(along_, br_.z(2));
  for (auto& cc : comps_) evaluate(cc, p);
  return true;
}

// The long-wave branch's a4 changes sign between rows a0 (negative) and a1 (positive): the
// codimension-2 point a2 = a4 = 0, where a finite-K hump leaves K = 0, solved by regula falsi
// on a4 along the long-wave branch. The new branch (the symmetric hump) starts at a1, its
// maximum over K found from the mass mode's eigenvalue on a few small K and followed.
bool Tracer::hump_leaves_zero(double a0, const Eigen::Vector3d& z0, double a1, const Eigen::Vector3d& z1) {
  auto a4_at = [&](double a, Eigen::Vector3d& z, std::string& why) {
    if (!neutral_point(br_, a, z, &why)) return static_cast<double>(NAN);
    return br_.lw.expand(cache_->class_pencil(at(a, z(2)), Symmetry::Symmetric).pencil).a4;
  };
  std::string why;
  Eigen::Vector3d zl = z0, zh = z1;
  double lo = a0, hi = a1, flo = a4_at(a0, zl, why), fhi = a4_at(a1, zh, why);
  double as = a1;
  Eigen::Vector3d zs = zh;
  if (flo > 0 && fhi > 0) {
    // a4 > 0 already at the row the run started from (the start of a branch, or of a run
    // after an audit): the hump leaves from there.
    as = a0, zs = zl;
  } else if (!(flo <= 0 && fhi > 0)) {
    std::ostringstream m;
    m << "long-wave branch between " << along_name() << " = " << a0 << " and " << a1 << ": a4 does not change sign ("
      << flo << ", " << fhi << (why.empty() ? "" : "; " + why) << ")";
    curve_.message = m.str();
    return false;
  }
  IllinoisBracket br{lo, hi, flo, fhi};
  for (int it = 0; it < 60 && flo <= 0 && br.hi - br.lo > 1e-12; ++it) {
    const double m = br.next();
    Eigen::Vector3d zm = zl + br.fraction(m) * (zh - zl);
    const double fm = a4_at(m, zm, why);
    if (!std::isfinite(fm)) {
      curve_.message = "long-wave branch at " + along_name() + " = " + std::to_string(m) + ": " + why;
      return false;
    }
    as = m, zs = zm;
    if (std::abs(fm) < 1e-10) break;
    (br.update(m, fm) ? zh : zl) = zm;
  }
  // The hump at a1: the mass mode continued to a few small K (nearest the expansion's
  // eigenvalue), the largest growth followed to its maximum.
  Eigen::Vector3d z1n = z1;
  if (!neutral_point(br_, a1, z1n, &why)) {
    curve_.message = "long-wave branch at " + along_name() + " = " + std::to_string(a1) + ": " + why;
    return false;
  }
  const auto p1 = at(a1, z1n(2));
  const ClassPencil& cp = cache_->class_pencil(p1, Symmetry::Symmetric);
  const LongWaveExpansion e = br_.lw.expand(cp.pencil);
  FollowedMode best;
  double top = -HUGE_VAL;
  for (double K : {0.02, 0.05, 0.1, 0.2, 0.4}) {
    Eigenpair ep;
    if (!nearest_eigenpair(cp.pencil, K, long_wave_omega(e, K), ep)) continue;
    if (ep.omega.real() > top) {
      top = ep.omega.real();
      best.symmetry = Symmetry::Symmetric;
      best.K = K;
      best.omega = ep.omega;
      best.right = ep.right;
      best.left = ep.left;
    }
  }
  const FollowResult r = follow_to_maximum(cp.pencil, best, 1e-10, 40, 1e-4);
  curve_.competitor_solves += r.solves;
  if (!r.converged) {
    curve_.message = "the hump leaving K = 0 near " + along_name() + " = " + std::to_string(as) + ": " + r.message;
    return false;
  }
  Branch nb = promote(finite_competitor(best), a1, Eigen::Vector3d(best.omega.imag(), best.K, z1n(2)));
  Eigen::Vector3d zn = nb.z;
  if (!neutral_point(nb, a1, zn, &why)) {
    curve_.message = "the hump leaving K = 0 near " + along_name() + " = " + std::to_string(as) + ": " + why;
    return false;
  }
  nb.z = zn;
  row(as, zs);
  BranchSwitch sw;
  sw.along = as;
  sw.mu = zs(2);
  sw.from_branch = branch_id_;
  sw.from_symmetry = br_.symmetry;
  sw.K_from = 0;
  sw.long_wave_from = true;
  br_.z = zs;
  comps_.push_back(demote(br_));
  br_ = std::move(nb);
  ++branch_id_;
  sw.to_branch = branch_id_;
  sw.to_symmetry = br_.symmetry;
  sw.K_to = 0;  // the hump leaves K = 0 there; its K at the next row is the first row's
  sw.long_wave_to = false;
  curve_.switches.push_back(sw);
  std::ostringstream m;
  m << "  branch switch at " << along_name() << " = " << sw.along << ": S long-wave -> S finite K (a4 = 0, the hump leaves K = 0), "
    << mu_name() << " = " << sw.mu << " (not yet audited)";
  say(m.str());
  along_ = a1;
  row(along_, br_.z);
  const auto p = at(along_, br_.z(2));
  for (auto& cc : comps_) evaluate(cc, p);
  return true;
}

Tracer::Walk Tracer::walk_back(Competitor& c, const CurvePoint& a, const CurvePoint& b, double& where) {
  double t = 1, h = 1;  // c is known at the fraction t of the chord from a to b
  while (h >= 1.0 / 256) {
    const double s = std::max(0.0, t - h);
    Competitor e = c;
    if (!evaluate(e, at(a.along + s * (b.along - a.along), a.mu + s * (b.mu - a.mu)))) {
      h *= 0.5;
      continue;
    }
    c = e, t = s;
    if (c.value <= 0) {
      where = a.along + t * (b.along - a.along);
      return Walk::Stable;
    }
    if (t == 0) return Walk::Reached;
    h = std::min(1.0, 2 * h);
  }
  return Walk::Lost;
}

}  // namespace nc::tracing
