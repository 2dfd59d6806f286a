#include "neutral/neutral/brute_force.hpp"

#include <cmath>
#include <stdexcept>

namespace nc {

DominantGrowth dominant_growth(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                               const std::vector<double>& Ks) {
  const StabilityPoint pt(problem, grid, p);
  std::vector<std::pair<double, Symmetry>> best;
  for (double K : Ks) {
    // A K where every computed mode moves with N (none resolved) counts as no growth there.
    try {
      const Mode m = least_stable(pt.dispersion(), K);
      best.push_back({m.growth(), m.symmetry});
    } catch (const std::runtime_error&) {
      best.push_back({-HUGE_VAL, Symmetry::Symmetric});
    }
  }
  try {
    return {refine_dominant(pt.dispersion(), Ks, best).mode, true};
  } catch (const std::runtime_error&) {
    size_t k = 0;
    for (size_t i = 1; i < best.size(); ++i)
      if (best[i].first > best[k].first) k = i;
    return {least_stable(pt.dispersion(), Ks[k]), false};
  }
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
