#include "neutral/stability/stability_point.hpp"

#include <cmath>
#include <stdexcept>

namespace nc {

Grid check_grid(const Grid& g) {
  const int n2 = check_resolution(g.N);
  return g.method == Method::Chebyshev ? make_chebyshev_grid(n2) : make_fd_grid(n2, g.fd_order);
}

StabilityPoint::StabilityPoint(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p)
    : fine_(problem, grid),
      check_(problem, check_grid(grid)),
      fine_state_(solve_base_state(fine_, p)),
      check_state_(solve_base_state_from(check_, p, [&] {
        // Warm start on the check grid: interpolate the fine solution.
        BaseState warm;
        const int n = fine_.grid().n_nodes(), n2 = check_.grid().n_nodes(), nb = fine_.n_base_fields();
        warm.x.resize(check_.size());
        for (int k = 0; k < nb; ++k) {
          const Eigen::VectorXd f = fine_state_.x.segment(k * n, n);
          for (int i = 0; i < n2; ++i) warm.x(k * n2 + i) = interpolate(fine_.grid(), f, check_.grid().y(i));
        }
        warm.x.tail(check_.size() - nb * n2) = fine_state_.x.tail(fine_.size() - nb * n);
        return warm;
      }())),
      relation_(std::make_unique<DispersionRelation>(fine_, fine_state_, check_, check_state_)) {}

Mode least_stable(const DispersionRelation& d, double K, const Symmetry* only, bool vectors) {
  Mode best;
  bool found = false;
  for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    if (only && *only != s) continue;
    const auto m = d.modes(K, s, 1, vectors);
    if (!m.empty() && (!found || m[0].growth() > best.growth())) {
      best = m[0];
      found = true;
    }
  }
  if (!found) throw std::runtime_error("no physical mode at K = " + std::to_string(K));
  return best;
}

Maximum maximise_growth(const DispersionRelation& d, Symmetry s, double a, double b, double c, double tol) {
  const double r = 0.5 * (3.0 - std::sqrt(5.0));
  Maximum out;
  auto g = [&](double K) {
    ++out.evaluations;
    try {
      return least_stable(d, K, &s).growth();
    } catch (const std::runtime_error&) {
      return -HUGE_VAL;  // nothing resolved in this class at K
    }
  };
  double x = b, fx = g(b);
  while (c - a > tol) {
    // Probe the larger of the two intervals around x.
    const bool right = (c - x) > (x - a);
    const double u = right ? x + r * (c - x) : x - r * (x - a);
    const double fu = g(u);
    if (fu > fx) {
      (right ? a : c) = x;
      x = u;
      fx = fu;
    } else {
      (right ? c : a) = u;
    }
  }
  out.mode = least_stable(d, x, &s);
  return out;
}

Maximum refine_dominant(const DispersionRelation& d, const std::vector<double>& Ks,
                        const std::vector<std::pair<double, Symmetry>>& best) {
  if (Ks.size() < 3) throw std::runtime_error("a K range needs at least 3 points");
  size_t k = 0;
  for (size_t i = 1; i < best.size(); ++i)
    if (best[i].first > best[k].first) k = i;
  const Symmetry s = best[k].second;
  if (k > 0 && k + 1 < Ks.size()) return maximise_growth(d, s, Ks[k - 1], Ks[k], Ks[k + 1]);
  // At an end: probe between the end and its neighbour, closer to the end each time.
  const double end = Ks[k], inner = Ks[k == 0 ? 1 : k - 1];
  for (int j = 1; j <= 6; ++j) {
    const double probe = end + (inner - end) * std::pow(0.5, j);
    if (least_stable(d, probe, &s).growth() > best[k].first)
      return k == 0 ? maximise_growth(d, s, end, probe, inner) : maximise_growth(d, s, inner, probe, end);
  }
  throw std::runtime_error("the largest growth lies at the edge of the K range searched (K = " + std::to_string(end) +
                           "); widen the range");
}

Maximum dominant_mode(const DispersionRelation& d, const std::vector<double>& Ks) {
  std::vector<std::pair<double, Symmetry>> best;
  for (double K : Ks) {
    const Mode m = least_stable(d, K);
    best.push_back({m.growth(), m.symmetry});
  }
  return refine_dominant(d, Ks, best);
}

}  // namespace nc
