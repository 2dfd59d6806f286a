#include "neutral/neutral/neutral_curve.hpp"

#include "neutral/core/work_counters.hpp"
#include "tracer.hpp"

namespace nc {
namespace tracing {

void Tracer::row(double along, const Eigen::Vector3d& z) {
  curve_.points.push_back({along, z(2), z(1), z(0), br_.symmetry, branch_id_, br_.long_wave(),
                           br_.long_wave() ? br_.lw.c1 : -z(0) / z(1)});
  // A long-wave row where the mass mode grows at first order (Re w1 beyond round-off): kept,
  // as the trace goes on past such a stretch, but said, once per stretch.
  const bool first_order = br_.long_wave() && std::abs(br_.lw.re_w1) > kFirstOrderGrowth;
  if (first_order && !first_order_stretch_) {
    std::ostringstream m;
    m << "from " << along_name() << " = " << along << " (" << mu_name() << " = " << z(2)
      << "): long-wave rows where the discrete mass mode grows at first order in K (Re w1 = " << br_.lw.re_w1
      << "): two of L0's null branches have coalesced (a wall-row artefact of the grid, docs/validation.md), so a2 = 0 "
         "is not a neutral point there; increase discretization.N";
    curve_.warnings.push_back(m.str());
    say("  warning: " + m.str());
  }
  first_order_stretch_ = first_order;
  curve_.last_residual = NAN;
  tell(TraceEvent::Row);
}

bool Tracer::accept_row(double a, const Eigen::Vector3d& z) {
  const auto p = at(a, z(2));
  if (!curve_.points.empty() && (o_.to - o_.from) * (a - along_) < 0) {
    crossing_ = kFold;
    return true;
  }
  at_last_row_ = comps_;
  bool stop = false;
  double first_cross = HUGE_VAL;
  std::vector<size_t> lost;
  for (size_t j = 0; j < comps_.size(); ++j) {
    Competitor& c = comps_[j];
    if (std::isfinite(c.active_from) && (o_.to - o_.from) * (a - c.active_from) < 0) continue;
    if (!due(c, a)) continue;
    const Competitor seen = c;
    const double before = c.value;
    bool followed = evaluate(c, p) && !jumped(seen, c, a);
    if (!followed && c.kind == Kind::FiniteK) {
      c = seen;
      followed = follow_over_skipped_rows(c, p);
    }
    if (!followed) {
      // Lost (its maximum moved by half its K, merged, or was not followed across a long
      // step): kept stale, it would never warn again, and the next audit may be a chunk away
      // (figure 6 from nubar 0.23: the A hump near K = 2.4 lost at the first step, the S
      // branch traced on past the S -> A switch at 0.2451 and around its fold).
      c = seen;
      lost.push_back(j);
      continue;
    }
    if (std::isfinite(seen.seen_at) && std::abs(a - seen.seen_at) > 0) {
      // The larger of this rate and half the last: a growth that flattens for a step is not
      // taken as one that stopped moving.
      const double r = std::abs(c.value - seen.value) / std::abs(a - seen.seen_at);
      c.rate = std::isfinite(seen.rate) ? std::max(r, 0.5 * seen.rate) : r;
    }
    c.seen_at = a;
    if (c.value <= 0) continue;
    if (c.kind == Kind::FiniteK && crossed_while_skipped(j, seen)) return true;
    const double t = before < 0 ? before / (before - c.value) : 0.0;
    if (t < first_cross) first_cross = t, stop = true, crossing_ = static_cast<int>(j);
  }
  if (!stop && br_.long_wave()) {
    // a4 > 0 on the long-wave branch: Re Omega = a4 K^4 > 0 at a2 = 0, a finite-K hump has
    // left K = 0 and is unstable first.
    try {
      const double a4 = br_.lw.where == p ? br_.lw.a4 : br_.lw.expand(cache_->class_pencil(p, Symmetry::Symmetric).pencil).a4;
      if (a4 > 0) stop = true, crossing_ = kHumpLeavesZero;
    } catch (const std::exception&) {
      // the expansion at the accepted point was just computed; a failure here is caught there
    }
  }
  if (!stop && br_.kind == Kind::FiniteK && z(1) < o_.long_wave_K) {
    for (size_t j = 0; j < comps_.size(); ++j)
      if (comps_[j].kind == Kind::LongWave) stop = true, crossing_ = static_cast<int>(j);
  }
  if (stop) {
    cross_along_ = a;
    cross_z_ = z;
    return true;
  }
  br_.z = z;
  along_ = a;
  row(a, z);
  snapshot();
  if (lost.empty()) return false;
  // An audit at this row: its scan finds the lost humps where they are now. Not for a hump
  // whose growth, at its last rate, cannot reach zero before the next chunk end's audit finds
  // it anyway (on figure 6, five audits of 80 spectra for humps at growth -1.5 and below).
  bool audit_here = false;
  for (size_t j : lost) {
    const Competitor& c = comps_[j];
    const bool far = c.kind == Kind::FiniteK && std::isfinite(c.rate) && c.value < 0 &&
                     -c.value > 2 * c.rate * std::abs(next_chunk_end(a) - c.seen_at);
    audit_here = audit_here || !far;
  }
  for (size_t k = lost.size(); k-- > 0;) comps_.erase(comps_.begin() + static_cast<long>(lost[k]));
  if (!audit_here) return false;
  crossing_ = kAuditHere;
  return true;
}

double Tracer::next_chunk_end(double a) const {
  const double dir = o_.to > o_.from ? 1.0 : -1.0;
  return o_.from + dir * o_.chunk * (std::floor(dir * (a - o_.from) / o_.chunk + 1e-9) + 1);
}

bool Tracer::trace_to(double end) {
  if (br_.long_wave()) return trace_long_wave_to(end);
  crossing_ = -1;
  NeutralAdapter neutral_adapter(*br_.ns, plane_.along);
  TracedAdapter& adapter = neutral_adapter;
  std::vector<double> pa = at(along_, br_.z(2));
  ArclengthOptions ao;
  ao.parameter = along_name();
  ao.start = along_;
  ao.stop = end;
  ao.initial_step = std::min(o_.max_step, std::abs(end - along_)) / 2;
  ao.max_step = o_.max_step;
  ao.min_step = 1e-7;
  // |F| <= 1e-11: F's column in mu is about 6e-4 (figure 6, nubar 0.05), so 1e-9 left a row's
  // width free by 6e-8 relative, and rows at one nubar moved by that with the step path.
  ao.tolerance = 1e-11;
  adapter.set_trust(along_, br_.z(2), 2 * o_.max_step);
  bool first = true, stop = false;
  ao.on_accept = [&](double a, const Eigen::VectorXd& x) {
    const Eigen::Vector3d z = adapter.full(x);
    adapter.set_trust(a, z(2), 2 * o_.max_step);
    if (first) {  // the start, already a row
      first = false;
      return;
    }
    if (!br_.long_wave()) {
      br_.ns->set_parameter(plane_.along, a);
      try {
        const NeutralEvaluation e = br_.ns->evaluate(z);
        br_.ns->set_borders(e.phi, e.psi);
      } catch (const std::exception&) {
        // the old borders still serve: they only need to keep the bordered matrix regular
      }
    }
    if (accept_row(a, z)) {
      stop = true;
      adapter.halt();
    }
  };
  const ArclengthResult r = continue_arclength(adapter, adapter.reduced(br_.z), pa, ao);
  if (stop) return false;
  if (!r.finished) {
    curve_.message = "tracing stopped: " + r.message;
    curve_.last_residual = r.last_residual;
    if (!adapter.last_refusal().empty()) curve_.message += "; the last evaluation refused: " + adapter.last_refusal();
    return false;
  }
  return true;
}

NeutralCurve Tracer::run() {
  const std::clock_t start = std::clock();
  trace();
  curve_.total_cpu = double(std::clock() - start) / CLOCKS_PER_SEC;
  return curve_;
}

void Tracer::trace() {
  try {
    first_point();
  } catch (const std::exception& e) {
    curve_.message = std::string("no starting point: ") + e.what();
    return;
  }
  if (curve_.points.empty()) return;  // stable in the whole window (curve_.note)
  const double dir = o_.to > o_.from ? 1.0 : -1.0;
  try {
    if (!audit()) return;
    // Audits on the grid from + k chunk, whatever restart happened: chunk ends are rows, and
    // the same rows (0.15, 0.25, ... in figure 6) whichever row a restart began from.
    auto next_on_grid = [&](double a) { return next_chunk_end(a); };
    double next_audit = next_on_grid(along_);
    while (dir * (o_.to - along_) > 1e-12) {
      // The next value of `at` beyond along_ (after a restore too): the trace lands there.
      double next_at = o_.to;
      for (double v : o_.at)
        if (dir * (v - along_) > 1e-12 && dir * (v - next_at) < 0) next_at = v;
      const double end = dir > 0 ? std::min({o_.to, next_audit, next_at}) : std::max({o_.to, next_audit, next_at});
      if (trace_to(end)) {
        along_ = end;
        if (dir * (next_audit - along_) <= 1e-12) {
          if (!audit()) return;
          next_audit = next_on_grid(along_);
        }
        continue;
      }
      if (crossing_ == kHumpLeavesZero) {
        if (!hump_leaves_zero(along_, br_.z, cross_along_, cross_z_)) return;
        continue;
      }
      if (crossing_ == kAuditHere || crossing_ == kFold) {
        const bool fold = crossing_ == kFold;
        restored_ = false;
        if (!audit()) return;
        if (fold && !restored_) {
          std::ostringstream m;
          m << "tracing stopped: the traced branch turns back in " << along_name() << " after " << along_name() << " = "
            << along_ << " (" << mu_name() << " = " << br_.z(2) << "), and the audit there finds no other mode unstable";
          curve_.message = m.str();
          return;
        }
        next_audit = next_on_grid(along_);
        continue;
      }
      if (crossing_ < 0) return;  // failed; message set
      if (!switch_between(along_, br_.z, cross_along_, cross_z_, crossing_)) return;
    }
  } catch (const std::exception& e) {
    std::ostringstream m;
    m << "tracing stopped after " << along_name() << " = " << along_ << ": " << e.what();
    curve_.message = m.str();
    return;
  }
  curve_.complete = true;
}

}  // namespace tracing

NeutralCurve trace_neutral_curve(const PdeProblem& problem, const Grid& grid, std::vector<double> p,
                                 const TraceOptions& options) {
  tracing::Tracer t(problem, grid, std::move(p), options);
  return t.run();
}

}  // namespace nc
