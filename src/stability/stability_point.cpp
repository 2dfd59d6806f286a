#include "neutral/stability/stability_point.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nc {

Grid check_grid(const Grid& g) {
  const int n2 = check_resolution(g.N);
  return g.method == Method::Chebyshev ? make_chebyshev_grid(n2) : make_fd_grid(n2, g.fd_order);
}

StabilityPoint::StabilityPoint(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                               bool keep_unconfirmed, bool screening)
    : fine_(problem, grid),
      check_(problem, check_grid(grid)),
      fine_state_(solve_base_state(fine_, p)),
      check_state_(solve_base_state_from(check_, p, interpolate_state(fine_, fine_state_, check_))),
      relation_(std::make_unique<DispersionRelation>(fine_, fine_state_, check_, check_state_, 1e-4, keep_unconfirmed, screening)) {}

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
  // Brent's method (golden section safeguarding successive parabolic interpolation): the
  // growth is smooth near its maximum, so parabolic steps converge superlinearly, in about a
  // third of golden section's evaluations (each one a dense spectrum).
  Maximum out;
  auto f = [&](double K) {  // minimised: minus the growth
    ++out.evaluations;
    try {
      return -least_stable(d, K, &s).growth();
    } catch (const std::runtime_error&) {
      return HUGE_VAL;  // nothing resolved in this class at K
    }
  };
  const double golden = 0.5 * (3.0 - std::sqrt(5.0));
  double x = b, w = b, v = b, fx = f(b), fw = fx, fv = fx;
  double step = 0, previous_step = 0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (a + c), tol1 = 0.5 * tol + 1e-12 * std::abs(x), tol2 = 2 * tol1;
    if (std::abs(x - mid) <= tol2 - 0.5 * (c - a)) break;
    bool parabolic = false;
    if (std::abs(previous_step) > tol1) {
      const double r = (x - w) * (fx - fv), q0 = (x - v) * (fx - fw);
      double p = (x - v) * q0 - (x - w) * r, q = 2 * (q0 - r);
      if (q > 0) p = -p;
      q = std::abs(q);
      if (std::abs(p) < std::abs(0.5 * q * previous_step) && p > q * (a - x) && p < q * (c - x)) {
        previous_step = step;
        step = p / q;
        const double u = x + step;
        if (u - a < tol2 || c - u < tol2) step = x < mid ? tol1 : -tol1;
        parabolic = true;
      }
    }
    if (!parabolic) {
      previous_step = (x < mid ? c : a) - x;
      step = golden * previous_step;
    }
    const double u = std::abs(step) >= tol1 ? x + step : x + (step > 0 ? tol1 : -tol1);
    const double fu = f(u);
    if (fu <= fx) {
      (u < x ? c : a) = x;
      v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
    } else {
      (u < x ? a : c) = u;
      if (fu <= fw || w == x) v = w, fv = fw, w = u, fw = fu;
      else if (fu <= fv || v == x || v == w) v = u, fv = fu;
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

double MaximumErrors::largest() const { return std::max({K, growth, frequency, speed}); }

MaximumErrors maximum_errors(const DispersionRelation& d, const Mode& m) {
  const Grid& g = d.base().grid();
  const double factor = error_factor(g), floor = eigenvalue_floor(g), h = 0.02 * m.K;
  const double Ks[3] = {m.K - h, m.K, m.K + h};
  cd fine[3], check[3];
  for (int j = 0; j < 3; ++j) {
    fine[j] = j == 1 ? m.omega : d.eigenvalue_near(Ks[j], m.symmetry, m.omega);
    check[j] = d.check_eigenvalue(Ks[j], m.symmetry, fine[j]);
  }
  // The vertex of the parabola through three equally spaced growths.
  auto vertex = [&](const cd* w) {
    const double a = w[0].real(), b = w[1].real(), c = w[2].real(), curv = a - 2 * b + c;
    return curv < 0 ? m.K + 0.5 * h * (a - c) / curv : m.K;
  };
  MaximumErrors e;
  const double dOmega = std::abs(fine[1] - check[1]);
  const double dK = std::abs(vertex(fine) - vertex(check));
  e.K = std::max(factor * dK / m.K, floor);
  e.growth_absolute = std::max(factor * dOmega, m.error * std::abs(m.omega));
  e.growth = e.growth_absolute / std::max(std::abs(m.growth()), 1e-300);
  e.frequency = std::max(factor * std::abs((fine[1] - check[1]).imag()), m.error * std::abs(m.omega)) /
                std::max(std::abs(m.frequency()), 1e-300);
  // speed = -Im(Omega)/K at the optimum: its own change, and the change from K's error.
  const double dspeed_dK = (-fine[2].imag() / Ks[2] + fine[0].imag() / Ks[0]) / (2 * h);
  const double speed_abs = factor * std::abs((fine[1] - check[1]).imag()) / m.K + std::abs(dspeed_dK) * e.K * m.K;
  e.speed = std::max(speed_abs / std::max(std::abs(m.speed()), 1e-300), floor);
  return e;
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
