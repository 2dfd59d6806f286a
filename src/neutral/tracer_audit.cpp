#include "tracer.hpp"

#include "neutral/core/parallel_cases.hpp"
#include "neutral/core/work_counters.hpp"

namespace nc::tracing {

void Tracer::snapshot() {
  snapshots_.push_back({along_, br_.kind, br_.symmetry, br_.z, br_.ns ? br_.ns->right_border() : Eigen::VectorXcd(),
                        br_.ns ? br_.ns->left_border() : Eigen::VectorXcd(), br_.lw, comps_, curve_.points.size(),
                        curve_.switches.size(), branch_id_});
}

void Tracer::restore(size_t s) {
  const Snapshot& snap = snapshots_[s];
  curve_.points.resize(snap.rows);
  curve_.switches.resize(snap.switches);
  branch_id_ = snap.branch_id;
  along_ = snap.along;
  comps_ = snap.comps;
  br_.kind = snap.kind;
  br_.symmetry = snap.symmetry;
  br_.z = snap.z;
  br_.lw = snap.lw;
  br_.ns.reset();
  if (snap.kind == Kind::FiniteK) {
    br_.ns = std::make_unique<NeutralSystem>(cache_, at(snap.along, snap.z(2)), plane_.mu, snap.symmetry);
    br_.ns->set_borders(snap.right, snap.left);
  }
  snapshots_.resize(s + 1);
  tell(TraceEvent::Discard);
}

// A full scan at coarse N just on the stable side of the last row: humps nobody follows join
// the competitors. One already unstable means a switch was missed since an earlier audit: it
// is followed back over the rows to the last audit where it was stable, the trace is restored
// to that audit (rows, switches, branch, competitors) with the new competitor added, and
// traced again from there. Returns false (message set) if no audit had it stable.
bool Tracer::audit() {
  const PhaseClock clock(curve_.scan_cpu);
  const double audited = along_;
  const double mu = br_.z(2);
  const auto found = humps(at(along_, mu * (1.0 - o_.stable_side)));
  const auto p = at(along_, mu);
  for (const auto& f : found) {
    if (!br_.long_wave() && same_hump(br_.symmetry, br_.z(1), f.symmetry, f.K)) continue;  // the traced one
    int followed = -1;
    for (size_t j = 0; j < comps_.size(); ++j)
      if (comps_[j].kind == Kind::FiniteK && same_hump(comps_[j].mode.symmetry, comps_[j].mode.K, f.symmetry, f.K))
        followed = static_cast<int>(j);
    Competitor c = finite_competitor(f);
    if (!evaluate(c, p)) continue;
    if (followed >= 0) {
      // A competitor at this hump: its state refreshed from the scan. A follow lost at some row
      // keeps its old K and value (accept_row skips it), so matching K proves nothing; found
      // unstable here, it was missed (seen: e_p = 0.9, N = 48, an A hump at K = 4.5 with growth
      // 0.45 below the traced S width at nubar 0.257).
      c.active_from = comps_[followed].active_from;
      if (c.value <= 0) {
        comps_[followed] = c;
        continue;
      }
      comps_.erase(comps_.begin() + followed);
    } else if (c.value <= 0) {
      comps_.push_back(c);
      continue;
    }
    // Missed: follow it back row by row to the last row where it is stable (or where it was
    // born: a hump that does not exist further back), then restart from the latest audit
    // before that row with it added, active from that row on.
    Competitor back = c;
    bool stable_found = false;
    double from_along = NAN;
    size_t k = curve_.points.size() - 1;  // back is known at row k (the audited row)
    if (!evaluate(back, at(curve_.points[k].along, curve_.points[k].mu))) k = 0;
    // Row by row along the chords between them, steps halved where it is lost: a hump born
    // between two rows (one that does not exist at the earlier row) may be stable at first.
    while (k > 0) {
      const Walk w = walk_back(back, curve_.points[k - 1], curve_.points[k], from_along);
      if (w == Walk::Lost) break;
      --k;  // restart from a snapshot at or before row k
      if (w == Walk::Stable) {
        stable_found = true;
        break;
      }
    }
    bool restored = false;
    if (stable_found) {
      for (size_t s = snapshots_.size(); s-- > 0 && !restored;) {
        if (snapshots_[s].rows > k + 1) continue;
        restore(s);
        back.active_from = from_along;
        comps_.push_back(back);
        restored = true;
        restored_ = true;
        std::ostringstream m;
        m << "  audit at " << along_name() << " = " << audited << ": a " << symmetry_code(f.symmetry) << " mode at K = " << f.K
          << " unstable and unseen since " << along_name() << " = " << from_along << "; tracing again from " << along_name()
          << " = " << along_;
        say(m.str());
      }
    }
    if (restored && ++restores_ > 8) {
      curve_.message = "audit at " + along_name() + " = " + std::to_string(audited) + ": tracing again found the same missed mode";
      return false;
    }
    if (!restored) {
      curve_.message = "audit at " + along_name() + " = " + std::to_string(audited) + ": an unstable " +
                       std::string(1, symmetry_code(f.symmetry)) + " mode at K = " + std::to_string(f.K) +
                       (stable_found ? " that no row before it had stable" : " born unstable (the boundary jumps there)");
      return false;
    }
    return true;
  }
  snapshot();
  tell(TraceEvent::Audit);
  return true;
}

}  // namespace nc::tracing
