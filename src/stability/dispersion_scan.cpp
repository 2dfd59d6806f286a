#include "neutral/stability/dispersion_scan.hpp"

#include <cmath>

#include "neutral/stability/pencil.hpp"

namespace nc {

DispersionScan scan_dispersion(const PdeProblem& problem, const DispersionRelation& d, double K_min, double K_max,
                               int n_K, int n_modes) {
  DispersionScan out;
  std::vector<double> Ks(n_K);
  std::vector<std::pair<double, Symmetry>> best(n_K, {-HUGE_VAL, Symmetry::Symmetric});
  for (int k = 0; k < n_K; ++k) {
    Ks[k] = K_min + (K_max - K_min) * k / (n_K - 1);
    for (Symmetry s : symmetry_classes(problem)) {
      ScanSample sample{Ks[k], s, d.modes(Ks[k], s, n_modes)};
      if (!sample.modes.empty() && sample.modes[0].growth() > best[k].first) best[k] = {sample.modes[0].growth(), s};
      out.samples.push_back(std::move(sample));
    }
  }
  out.dominant = refine_dominant(d, Ks, best);
  out.errors = maximum_errors(d, out.dominant.mode);
  return out;
}

}  // namespace nc
