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
  Mode best, unresolved;
  unresolved.omega = cd(-HUGE_VAL, 0);
  bool found = false;
  for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    if (only && *only != s) continue;
    const auto m = d.modes(K, s, 1, vectors, &unresolved);
    if (!m.empty() && (!found || m[0].growth() > best.growth())) {
      best = m[0];
      found = true;
    }
  }
  // The least stable mode is not the least stable resolved one when a growing mode that no
  // check proves spurious grows faster (a dispersion relation that drops unconfirmed modes):
  // the answer would rest on a mode the grid dropped (issue 10).
  if (unresolved.growth() > 0 && (!found || unresolved.growth() > best.growth()))
    throw unresolved_mode_error(unresolved, d.base().grid(), found ? best.growth() : -HUGE_VAL);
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
  if (k > 0 && k + 1 < Ks.size()) return polish_maximum(d, maximise_growth(d, s, Ks[k - 1], Ks[k], Ks[k + 1]));
  // At an end: probe between the end and its neighbour, closer to the end each time.
  const double end = Ks[k], inner = Ks[k == 0 ? 1 : k - 1];
  for (int j = 1; j <= 6; ++j) {
    const double probe = end + (inner - end) * std::pow(0.5, j);
    if (least_stable(d, probe, &s).growth() > best[k].first)
      return polish_maximum(d, k == 0 ? maximise_growth(d, s, end, probe, inner) : maximise_growth(d, s, inner, probe, end));
  }
  throw std::runtime_error("the largest growth lies at the edge of the K range searched (K = " + std::to_string(end) +
                           "); widen the range");
}

double MaximumErrors::largest() const { return std::max({K, growth, frequency, speed}); }

namespace {
// Re dOmega/dK of P's eigenvalue nearest sigma from its eigenvectors (that eigenvalue in *omega).
double pencil_slope(const Pencil& P, double K, cd sigma, cd* omega) {
  Eigenpair e;
  if (!nearest_eigenpair(P, K, sigma, e)) return NAN;
  if (omega) *omega = e.omega;
  return d_omega_dK(P, K, e).real();
}
}  // namespace

double growth_slope(const DispersionRelation& d, double K, Symmetry s, cd sigma, cd* omega) {
  if (d.is_sparse()) {
    // No left eigenvector on the sparse path: the central difference of eigenvalues converged
    // to round-off, h = 1e-3 K (its truncation, h^2/6 of the third derivative, moves the root
    // by about 1e-7 K).
    const double h = 1e-3 * K;
    const cd c = d.eigenvalue_near(K, s, sigma);
    const cd up = d.eigenvalue_near(K + h, s, c), down = d.eigenvalue_near(K - h, s, c);
    if (omega) *omega = c;
    return (up.real() - down.real()) / (2 * h);
  }
  return pencil_slope(d.pencil(s).pencil, K, sigma, omega);
}

Maximum polish_maximum(const DispersionRelation& d, const Maximum& brent) {
  // Brent on the growth stops where the growth's round-off (about 1e-11 of it) hides its
  // change: at a flat maximum (g'' ~ 1) that leaves K off by sqrt(2 1e-11 / g'') ~ 5e-6, on
  // every grid alike. The slope crosses zero with slope g'' and its own round-off is of the
  // order of the eigenvalue's, so its root is K to about 1e-10. Chord steps on the slope from
  // Brent's K; the result is kept only if it stays the same mode within 2% of K.
  const Mode& m = brent.mode;
  const Symmetry s = m.symmetry;
  cd w0 = m.omega;
  double K0 = m.K, g0 = growth_slope(d, K0, s, m.omega, &w0);
  if (!std::isfinite(g0)) return brent;
  double K1 = K0 + (g0 > 0 ? 1e-3 : -1e-3) * K0;
  cd w1 = w0;
  double g1 = growth_slope(d, K1, s, w0, &w1);
  Maximum out = brent;
  out.evaluations += 2;
  // The curvature from this first chord (1e-3 K apart) and kept: a chord recomputed from
  // steps near the root is the slope's round-off over 1e-10 K and can have either sign
  // (seen at point A, e_w 0.97, N = 96). Chord steps then converge by 1e-3 a step.
  const double curvature = (g1 - g0) / (K1 - K0);
  if (!(curvature < 0) || !std::isfinite(g1)) return brent;  // not a maximum in reach of the slope
  for (int it = 0; it < 6 && std::isfinite(g1); ++it) {
    const double K2 = K1 - g1 / curvature;
    if (!(std::abs(K2 - m.K) <= 0.02 * m.K)) return brent;
    const bool done = std::abs(K2 - K1) <= 1e-12 * K1;
    K1 = K2;
    w0 = w1;
    g1 = growth_slope(d, K1, s, w0, &w1);
    out.evaluations += 1;
    if (done) break;
  }
  if (!std::isfinite(g1)) return brent;
  try {
    const Mode polished = least_stable(d, K1, &s);
    // The same mode, and no lower than Brent's beyond the growth's round-off.
    if (std::abs(polished.omega - w1) > 1e-6 * std::abs(w1) || polished.growth() < m.growth() - 1e-9 * std::abs(m.omega))
      return brent;
    out.mode = polished;
  } catch (const std::runtime_error&) {
    return brent;
  }
  return out;
}

MaximumErrors maximum_errors(const DispersionRelation& d, const Mode& m) {
  const Grid& g = d.base().grid();
  const double factor = error_factor(g), floor = eigenvalue_floor(g), h = 0.02 * m.K;
  const double Ks[3] = {m.K - h, m.K, m.K + h};
  cd fine[3];
  for (int j = 0; j < 3; ++j) fine[j] = j == 1 ? m.omega : d.eigenvalue_near(Ks[j], m.symmetry, m.omega);
  const cd check = d.check_eigenvalue(m.K, m.symmetry, m.omega);
  MaximumErrors e;
  const double dOmega = std::abs(fine[1] - check);
  // K: the grid's part, the Newton step -delta g' / g'' by which the maximum moves between N
  // and 1.5 N (delta g' the change of the growth's slope at m.K, from the eigenvectors on
  // each grid), and the solver's, the step g'/g'' that would take K to the N grid's own
  // maximum. Before, the grid's part was the move of the vertex of the parabola through the
  // three growths on each grid: the check grid's growth round-off (1.6e-10 over 20 shifts at
  // point B, e_w 0.5, N = 72) moves that vertex by 0.5 h / (g'' h^2) = 17 times it, as much as
  // the grid's move there: it read 3.8e-10 against 3.2e-9 (docs/accuracy.md). The slope's
  // round-off there, 6e-10, moves K by 5e-11.
  const double curvature = (fine[0].real() - 2 * fine[1].real() + fine[2].real()) / (h * h);
  const double slope = growth_slope(d, m.K, m.symmetry, m.omega, nullptr);
  double slope_change;  // check grid's slope at m.K minus the main grid's
  if (d.is_sparse()) {
    // No eigenvectors: central differences over the three points on each grid (h = 0.02 K; the
    // truncation, nearly the same on both grids, cancels in the difference, and a smaller h
    // would raise the round-off).
    const cd c0 = d.check_eigenvalue(Ks[0], m.symmetry, fine[0]), c2 = d.check_eigenvalue(Ks[2], m.symmetry, fine[2]);
    slope_change = ((c2 - c0).real() - (fine[2] - fine[0]).real()) / (2 * h);
  } else {
    slope_change = pencil_slope(d.check_pencil(m.symmetry).pencil, m.K, check, nullptr) - slope;
  }
  const bool maximum = curvature < 0 && std::isfinite(slope);
  const double solver = maximum ? std::abs(slope / curvature) : 0.0;
  const double grid = maximum && std::isfinite(slope_change) ? std::abs(slope_change / curvature) : 0.0;
  e.K = std::max((factor * grid + solver) / m.K, floor);
  e.growth_absolute = std::max(factor * dOmega, m.error * std::abs(m.omega));
  e.growth = e.growth_absolute / std::max(std::abs(m.growth()), 1e-300);
  // A frequency not resolved from zero (a stationary mode: Rayleigh-Benard's is zero by
  // symmetry, to round-off) has no relative error of its own: there it is relative to |Omega|,
  // the scale its absolute error is measured on (before: 1e283, relative to 1e-300). Not
  // resolved: not above its error estimate, nor above the eigenvalue's round-off floor (a
  // round-off frequency of 3.4e-12 whose check-grid value happened to agree to 1e-13 read as
  // resolved, relative error 0.029, Rayleigh-Benard at N = 32 built with AVX-512).
  e.frequency_absolute = std::max(factor * std::abs((fine[1] - check).imag()), m.error * std::abs(m.omega));
  const double f = std::abs(m.frequency());
  const bool resolved = f > std::max(e.frequency_absolute, floor);
  e.frequency = e.frequency_absolute / (resolved ? f : std::max(std::abs(m.omega), 1e-300));
  // speed = -Im(Omega)/K at the optimum: its own change, and the change from K's error.
  const double dspeed_dK = (-fine[2].imag() / Ks[2] + fine[0].imag() / Ks[0]) / (2 * h);
  const double speed_abs = factor * std::abs((fine[1] - check).imag()) / m.K + std::abs(dspeed_dK) * e.K * m.K;
  const double c = std::abs(m.speed());
  e.speed = std::max(speed_abs / (c > std::max(speed_abs, floor / m.K) ? c : std::max(std::abs(m.omega) / m.K, 1e-300)), floor);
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
