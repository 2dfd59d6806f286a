#include "neutral/neutral/brute_force.hpp"

#include <cmath>
#include <stdexcept>

namespace nc {

DominantGrowth dominant_growth(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                               const std::vector<double>& Ks) {
  const StabilityPoint pt(problem, grid, p);
  const DispersionRelation& d = pt.dispersion();
  const size_t n = Ks.size();
  // Growth of the least stable mode of each class at each K (-inf where nothing is resolved).
  std::vector<double> g[2];
  Mode unresolved;
  unresolved.omega = cd(-HUGE_VAL, 0);
  for (int c = 0; c < 2; ++c) {
    const Symmetry s = c ? Symmetry::Antisymmetric : Symmetry::Symmetric;
    for (double K : Ks) {
      const auto m = d.modes(K, s, 1, false, &unresolved);
      g[c].push_back(m.empty() ? -HUGE_VAL : m[0].growth());
    }
  }
  double filtered = -HUGE_VAL;
  for (int c = 0; c < 2; ++c)
    for (double x : g[c]) filtered = std::max(filtered, x);
  // A growing raw mode that the resolution check rejects everywhere means the grid is too
  // coarse for this point: say so rather than call the flow stable.
  if (filtered <= 0) {
    for (double K : Ks)
      for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
        const auto raw = d.raw(K, s);
        if (!raw.empty() && raw.front().omega.real() > 0 && d.modes(K, s, 1).empty())
          throw SolveError("unresolved: at K = " + std::to_string(K) + " a growing mode (Re Omega = " +
                           std::to_string(raw.front().omega.real()) + ") moves with N; increase discretization.N");
      }
  }
  // Every interior local maximum of each class is refined (the global grid maximum may sit on
  // the wrong hump near neutrality); an end maximum counts as the end value (the trivial mass
  // mode as K -> 0, or a range to widen).
  DominantGrowth out{Mode{}, false};
  double top = -HUGE_VAL;
  for (int c = 0; c < 2; ++c) {
    const Symmetry s = c ? Symmetry::Antisymmetric : Symmetry::Symmetric;
    for (size_t k = 0; k < n; ++k) {
      if (!std::isfinite(g[c][k])) continue;
      const bool interior = k > 0 && k + 1 < n && g[c][k] >= g[c][k - 1] && g[c][k] >= g[c][k + 1];
      const bool end = (k == 0 && n > 1 && g[c][0] > g[c][1]) || (k + 1 == n && n > 1 && g[c][k] > g[c][k - 1]);
      if (interior) {
        const Maximum m = maximise_growth(d, s, Ks[k - 1], Ks[k], Ks[k + 1], 1e-6);
        if (m.mode.growth() > top) top = m.mode.growth(), out = {m.mode, true};
      } else if (end && g[c][k] > top) {
        top = g[c][k];
        out = {least_stable(d, Ks[k], &s), false};
      }
    }
  }
  if (!std::isfinite(top)) throw SolveError("no resolved mode on the K grid");
  // A growing physical mode that no check proves spurious and that grows faster than the
  // dominant resolved one would change the answer: the point is unresolved, not stable (seen at
  // width 80, nubar 0.31, e_p 0.94, N = 64: the A mode at K = 4.5 with growth 1.47 moves
  // 1.06e-4 against N = 96, and the resolved modes said -0.28).
  if (unresolved.growth() > top) throw unresolved_mode_error(unresolved, grid, top);
  return out;
}

DominantGrowth followed_growth(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                               const DominantGrowth& previous) {
  const StabilityPoint pt(problem, grid, p);
  const Symmetry s = previous.mode.symmetry;
  const double K = previous.mode.K;
  if (!previous.refined) return {least_stable(pt.dispersion(), K, &s), false};
  const Maximum m = maximise_growth(pt.dispersion(), s, K / 1.3, K, K * 1.3, 1e-6);
  return {m.mode, true};
}

double critical_by_bisection(const PdeProblem& problem, const Grid& grid, std::vector<double> p, int param, double lo,
                             double hi, const std::vector<double>& Ks, double tol) {
  auto growth = [&](double v) {
    p[param] = v;
    return dominant_growth(problem, grid, p, Ks).mode.growth();
  };
  double glo = growth(lo), ghi = growth(hi);
  if ((glo > 0) == (ghi > 0)) throw std::runtime_error("no sign change of the dominant growth in the bracket");
  while (hi - lo > tol * std::abs(hi)) {
    const double mid = 0.5 * (lo + hi), gm = growth(mid);
    if ((gm > 0) == (ghi > 0)) hi = mid, ghi = gm;
    else lo = mid, glo = gm;
  }
  return 0.5 * (lo + hi);
}

}  // namespace nc
