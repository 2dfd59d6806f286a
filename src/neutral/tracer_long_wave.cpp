#include "tracer.hpp"

#include "neutral/core/parallel_cases.hpp"
#include "neutral/core/work_counters.hpp"

namespace nc::tracing {

// The long-wave branch a2(along, mu) = 0 by natural continuation in `along` on ln mu: a secant
// predictor, Newton on a2 at fixed `along` (neutral_point), the step halved where Newton fails
// or mu moves by more than half, grown where it is easy, and held so that the chord between
// consecutive rows stays within row_tolerance of the curve (relative in mu: |d2 ln mu| h^2 / 8):
// a step whose chord is more than twice that off is taken again, shorter.
// Not LOCA: with one unknown its arclength corrector, started from a predictor 2% off in mu at
// the source wall's (e_w = 1) steep start, wandered in `along` and never recovered; the long-wave
// curve has no fold in `along` in any case traced (it would be reported here, as a step that
// cannot be taken).
bool Tracer::trace_long_wave_to(double end) {
  crossing_ = -1;
  const double dir = end > along_ ? 1.0 : -1.0;
  // The step the branch took last, across chunk ends and audits: half the step bound at each
  // chunk's start took figure 6 from nubar 0.3059 to 0.3159 at once where the width falls from
  // 52.8 to about 31, and 36 Newton iterations failed there before the step was halved.
  const double left = std::abs(end - along_);
  double h = std::isfinite(br_.lw.step) ? std::min(br_.lw.step, left) : std::min(o_.max_step, left) / 2;
  // d ln mu / d along over the last step; at the start the tangent -a2_along / a2_(ln mu): a
  // long-wave branch can leave a switch nearly vertically (e_w = 1, N = 64: width 51.7 at
  // nubar 0.305, 30.5 at 0.31), where a start at the old width is outside its Newton's reach.
  double a2_mu = NAN;
  double slope = long_wave_slope(along_, br_.z(2), &a2_mu);
  if (a2_mu < 0) {
    // a2 > 0 just below the row: long waves grow in narrower channels, so the row is no
    // boundary (e_w = 1, e_p = 0.93, N = 40: at the A -> long-wave crossing 0.304959 / 51.66,
    // the brute force finds S modes near K = 0.03 growing at nubar 0.31 from width 36 to 50;
    // a2 = 0 folds there, and the boundary drops to its lower root, about 30 at 0.31).
    std::ostringstream m;
    m << "tracing stopped: the long-wave branch at " << along_name() << " = " << along_ << " (" << mu_name() << " = "
      << br_.z(2) << ") has long waves growing below it (da2/d" << mu_name() << " = " << a2_mu
      << " < 0): the boundary jumps to a lower " << mu_name() << " there, which this tracer does not follow";
    curve_.message = m.str();
    return false;
  }
  std::string why;
  while (dir * (end - along_) > 1e-12) {
    const double step = std::min(h, std::abs(end - along_));
    const double an = std::abs(end - along_) - step <= 1e-12 ? end : along_ + dir * step;
    Eigen::Vector3d z = br_.z;
    if (std::isfinite(slope)) z(2) *= std::exp(slope * (an - along_));
    const LongWaveState saved = br_.lw;
    if (!neutral_point(br_, an, z, &why) || std::abs(std::log(z(2) / br_.z(2))) > std::log(1.5)) {
      br_.lw = saved;  // a wandering Newton must not choose the next branch
      h = 0.5 * step;
      if (h < 1e-7) {
        // A parameter out of its range there says more than Newton's failure.
        try {
          check_admissible(problem_, at(along_ + dir * 1e-6 * std::max(1.0, std::abs(along_)), br_.z(2)));
        } catch (const std::exception& ex) {
          why = ex.what();
        }
        std::ostringstream m;
        m << "tracing stopped: the long-wave branch (a2 = 0) has no neutral point within " << 2 * h << " beyond "
          << along_name() << " = " << along_ << " (" << mu_name() << " = " << br_.z(2) << ")" << (why.empty() ? "" : ": " + why);
        curve_.message = m.str();
        return false;
      }
      continue;
    }
    const double s_new = std::log(z(2) / br_.z(2)) / (an - along_);
    const double chord = std::isfinite(slope) ? std::abs(s_new - slope) * step / 8 : 0;
    // A chord far off the curve is not a row: the step is taken again, shorter (the first step
    // off a steep switch, e_w = 1: 0.305 -> 0.31 with the width 49.9 -> 33.7, an interpolation
    // 1e-2 off). Down to 1e-6 of the step bound: a kink that small is left to the rows.
    if (chord > 2 * o_.row_tolerance && step > 1e-6 * o_.max_step) {
      br_.lw = saved;
      h = step * std::max(0.2, 0.9 * std::sqrt(o_.row_tolerance / chord));
      continue;
    }
    slope = s_new;
    if (accept_row(an, z)) return false;
    h = std::min(o_.max_step, step * std::min(1.5, chord > 0 ? 0.9 * std::sqrt(o_.row_tolerance / chord) : 1.5));
    br_.lw.step = h;
  }
  return true;
}

double Tracer::long_wave_slope(double along, double mu, double* a2_mu) {
  try {
    LongWaveState s = br_.lw;
    LongWaveAdapter lw(*cache_, at(along, mu), plane_.along, plane_.mu, s);
    const Eigen::VectorXd x = lw.reduced(Eigen::Vector3d(0, 0, mu));
    std::vector<double> d;  // dF/dalong, dF/dmu
    if (!lw.parameter_derivatives(x, at(along, mu), {plane_.along, plane_.mu}, d) || d[1] == 0) return NAN;
    if (a2_mu) *a2_mu = d[1];  // F = a2 / scale, scale > 0
    if (along == along_ && mu == br_.z(2)) br_.lw.a2_lnmu = s.a2_lnmu;  // the next solve's first slope
    return -d[0] / (d[1] * mu);
  } catch (const std::exception&) {
    return NAN;
  }
}

// Stable at (along_, mu), mu the top of the window: the competitors followed in `along` at this
// mu (max_step a step, a fresh scan every chunk and wherever a hump is lost) until one turns
// unstable. Then along_ is where it did (its growth's root by regula falsi, on the unstable
// side) with comps_ there, and the boundary enters the window there; false if none does up to
// `to` (curve_.complete, no rows, the note says so).
bool Tracer::march_at(double mu) {
  const double dir = o_.to > o_.from ? 1.0 : -1.0;
  double next_scan = along_ + dir * o_.chunk;
  double top = -HUGE_VAL;
  while (dir * (o_.to - along_) > 1e-12) {
    const double a = dir > 0 ? std::min(o_.to, along_ + o_.max_step) : std::max(o_.to, along_ - o_.max_step);
    const std::vector<Competitor> before = comps_;
    bool lost = false;
    for (auto& c : comps_) lost = !evaluate(c, at(a, mu)) || lost;
    const bool rescan = lost || dir * (a - next_scan) >= -1e-12;
    if (rescan) {
      comps_ = competitors(humps(at(a, mu)), at(a, mu));
      next_scan = a + dir * o_.chunk;
    }
    int j = -1;
    for (size_t i = 0; i < comps_.size(); ++i) {
      if (comps_[i].kind == Kind::FiniteK) top = std::max(top, comps_[i].value);
      if (comps_[i].value > 0 && (j < 0 || comps_[i].value > comps_[j].value)) j = static_cast<int>(i);
    }
    if (j < 0) {
      along_ = a;
      continue;
    }
    if (!rescan && before[j].value <= 0) {
      IllinoisBracket br{along_, a, before[j].value, comps_[j].value};  // lo stable, hi unstable
      Competitor c = before[j];
      for (int it = 0; it < 40 && std::abs(br.hi - br.lo) > 1e-7 * std::max(1.0, std::abs(br.hi)); ++it) {
        const double m = br.next();
        if (!evaluate(c, at(m, mu))) break;
        br.update(m, c.value);
      }
      const double entry = br.hi;
      for (auto& k : comps_) evaluate(k, at(entry, mu));
      along_ = entry;
    } else {
      along_ = a;
    }
    std::ostringstream m;
    m << "stable below " << mu_name() << " = " << mu << " for " << along_name() << " from " << o_.from << " to " << along_
      << ": the boundary enters there";
    curve_.note = m.str();
    say("  " + curve_.note);
    return true;
  }
  std::ostringstream m;
  m << "stable below " << mu_name() << " = " << mu << " for " << along_name() << " from " << o_.from << " to " << o_.to
    << " (largest growth of a finite-K hump there " << top << "): no boundary in the window";
  curve_.note = m.str();
  curve_.complete = true;
  say("  " + curve_.note);
  return false;
}

}  // namespace nc::tracing
