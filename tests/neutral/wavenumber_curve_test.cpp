// The neutral curves of the verification problems by bordered continuation in the wavenumber
// (trace_wavenumber_curve), at reduced range and N.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "neutral/neutral/neutral_errors.hpp"
#include "neutral/neutral/wavenumber_curve.hpp"
#include "plane_poiseuille/plane_poiseuille.hpp"
#include "rayleigh_benard/rayleigh_benard.hpp"

using namespace nc;

namespace {
// The symmetric branch of plane Poiseuille flow from alpha = 1.02 (Re guess 5800), Re up to 2e4.
WavenumberCurveOptions poiseuille_options(const Symmetry* s, double K_min, double K_max) {
  WavenumberCurveOptions o;
  o.solve_for = "Re";
  o.K = 1.02;
  o.only = s;
  o.K_min = K_min;
  o.K_max = K_max;
  o.mu_max = 2e4;
  return o;
}
}  // namespace

// Plane Poiseuille flow, N = 64, Re up to 2e4 on both branches: the curve passes the nose of
// the tongue (one fold in alpha, at the largest alpha), its minimum refined is Orszag's (1971)
// critical point Re_c = 5772.22, alpha_c = 1.02056, c = 0.264, the traced minimum lies within
// a step of it above, and the dense QZ spectrum has an eigenvalue at every traced Omega = i omega.
TEST(WavenumberCurve, PlanePoiseuilleTongue) {
  const poiseuille::PlanePoiseuille problem;
  const Grid grid = make_chebyshev_grid(64);
  const Symmetry s = Symmetry::Symmetric;
  const WavenumberCurveOptions o = poiseuille_options(&s, 0.6, 2);
  const WavenumberCurve c = trace_wavenumber_curve(problem, grid, {5800.0}, o);
  ASSERT_TRUE(c.complete) << c.message;
  EXPECT_NEAR(c.critical.mu, 5772.22, 0.005);
  EXPECT_NEAR(c.critical.K, 1.02056, 0.00005);
  EXPECT_NEAR(c.critical.speed(), 0.264, 0.0005);
  const auto& lo = c.points[c.minimum];
  EXPECT_GE(lo.mu, c.critical.mu - 1e-6);
  EXPECT_LT(lo.mu - c.critical.mu, 1.0);
  ASSERT_EQ(c.folds.size(), 1u);
  const auto& nose = c.points[c.folds[0]];
  double Kmax = 0;
  for (const auto& p : c.points) Kmax = std::max(Kmax, p.K);
  EXPECT_EQ(nose.K, Kmax);
  EXPECT_GT(nose.K, 1.09);  // the nose lies beyond alpha_c, near alpha = 1.097 (N = 96: 1.0973 at Re 8.8e3)
  EXPECT_FALSE(c.points.back().lower);
  EXPECT_TRUE(c.points.front().lower);
  EXPECT_GT(c.points.front().mu, 2e4);  // both ends past mu_max
  EXPECT_GT(c.points.back().mu, 2e4);
  // Gaps filled: no two neighbours farther apart than two steps in (alpha, ln Re).
  for (size_t i = 1; i < c.points.size(); ++i)
    EXPECT_LE(std::hypot(c.points[i].K - c.points[i - 1].K, std::log(c.points[i].mu / c.points[i - 1].mu)), 2 * o.max_step + 1e-12) << i;
  for (size_t i = 0; i < c.points.size(); i += 4) {
    const auto& p = c.points[i];
    const StabilityPoint sp(problem, grid, {p.mu});
    const cd Omega = nearest_eigenpair(sp.dispersion().raw(p.K, s), cd(0, p.omega)).omega;
    EXPECT_LT(std::abs(Omega.real()), 1e-9) << "alpha " << p.K << " Re " << p.mu;
    EXPECT_LT(std::abs(Omega.imag() - p.omega), 1e-8) << "alpha " << p.K << " Re " << p.mu;
  }
}

// Rayleigh-Benard, rigid plates, Pr = 1, N = 24, k from 2 to 4.5: single-valued (no fold), the
// minimum refined is Ra_c = 1707.762 at k_c = 3.1163 (Reid & Harris 1958; Chandrasekhar 1961),
// stationary (omega = 0), and Ra(k = 2) is the curve's own end, bound hit exactly.
TEST(WavenumberCurve, RayleighBenardSingleValued) {
  const rayleigh_benard::RayleighBenard problem;
  const Grid grid = make_chebyshev_grid(24);
  WavenumberCurveOptions o;
  o.solve_for = "Ra";
  o.K = 3.1;
  o.K_min = 2;
  o.K_max = 4.5;
  const WavenumberCurve c = trace_wavenumber_curve(problem, grid, {1700.0, 1.0}, o);
  ASSERT_TRUE(c.complete) << c.message;
  EXPECT_NEAR(c.critical.mu, 1707.762, 0.001);
  EXPECT_NEAR(c.critical.K, 3.1163, 0.0001);
  EXPECT_TRUE(c.folds.empty());
  EXPECT_DOUBLE_EQ(c.points.front().K, 2.0);
  EXPECT_DOUBLE_EQ(c.points.back().K, 4.5);
  for (size_t i = 1; i < c.points.size(); ++i) EXPECT_GT(c.points[i].K, c.points[i - 1].K);
  for (const auto& p : c.points) EXPECT_LT(std::abs(p.omega), 1e-10);
  // The end point Ra(2) against the dense spectrum there: an eigenvalue at Omega = 0.
  const StabilityPoint sp(problem, grid, {c.points.front().mu, 1.0});
  const Symmetry s = c.symmetry;
  const cd Omega = nearest_eigenpair(sp.dispersion().raw(2.0, s), cd(0, 0)).omega;
  EXPECT_LT(std::abs(Omega), 1e-6);
}

namespace {

// Each row's estimate (estimate_wavenumber_curve_errors, on the check grid 1.5 N) against its
// true error: the same row re-converged on Chebyshev N = 96 (at its K, or at its mu where the
// estimate is of K). Issue 10, item 5: estimate >= true, and within a factor 100 of it.
void expect_row_estimates_bound_true_errors(const PdeProblem& problem, const Grid& grid, const std::vector<double>& p,
                                            const WavenumberCurveOptions& o) {
  const WavenumberCurve c = trace_wavenumber_curve(problem, grid, p, o);
  ASSERT_TRUE(c.complete) << c.message;
  const int mu = problem.param_index(o.solve_for);
  const std::vector<FixedKError> est = estimate_wavenumber_curve_errors(problem, grid, p, mu, c);
  ASSERT_EQ(est.size(), c.points.size());
  NeutralPointChecker fine(problem, make_chebyshev_grid(96), p, mu, true);
  double lo = HUGE_VAL, hi = 0;
  for (size_t i = 0; i < c.points.size(); ++i) {
    const auto& r = c.points[i];
    std::vector<double> q = p;
    q[mu] = r.mu;
    const CheckedPoint f = fine.holding(0, c.symmetry, q, r.omega, r.K, est[i].of_K ? 1 : 2);
    ASSERT_TRUE(f.converged) << f.message;
    const double true_error = est[i].of_K ? std::abs(r.K - f.K) / f.K : std::abs(r.mu - f.mu) / f.mu;
    EXPECT_GE(est[i].error, true_error) << "row " << i << " at K = " << r.K;
    EXPECT_LE(est[i].error, 100 * true_error) << "row " << i << " at K = " << r.K;
    lo = std::min(lo, est[i].error / true_error), hi = std::max(hi, est[i].error / true_error);
  }
  std::printf("%zu rows on %s: estimate / true from %.2f to %.2f\n", c.points.size(), grid.describe().c_str(), lo, hi);
}

}  // namespace

// Plane Poiseuille flow at Chebyshev N = 40 (Re_c 5772.234, 2e-6 off Orszag's), alpha 0.8 to
// 1.15 through the nose of the tongue, Re up to 2e4.
TEST(WavenumberCurve, PlanePoiseuilleRowEstimatesBoundTheirTrueErrors) {
  const Symmetry s = Symmetry::Symmetric;
  const WavenumberCurveOptions o = poiseuille_options(&s, 0.8, 1.15);
  expect_row_estimates_bound_true_errors(poiseuille::PlanePoiseuille(), make_chebyshev_grid(40), {5800.0}, o);
}

// Rayleigh-Benard, rigid plates, Pr = 1, at Chebyshev N = 12, k from 2 to 4.5.
TEST(WavenumberCurve, RayleighBenardRowEstimatesBoundTheirTrueErrors) {
  WavenumberCurveOptions o;
  o.solve_for = "Ra";
  o.K = 3.1;
  o.K_min = 2;
  o.K_max = 4.5;
  expect_row_estimates_bound_true_errors(rayleigh_benard::RayleighBenard(), make_chebyshev_grid(12), {1700.0, 1.0}, o);
}

// Issue 10: the Rayleigh-Benard curve's estimates fall with N (k 2 to 4.5). Before, the
// largest did not (2.5e-6 at N = 12, 7.9e-6 at 18, 3.9e-6 at 28, measured on main 8322e97):
// the critical point's frequency error was a round-off zero divided by the threshold 1e-10
// instead of counted absolute, and each row carried its own polish error (Newton at fixed k
// stopped at |g| < 1e-10, 5e-8 relative in Ra: rows' estimates 7.8e-8, 7.6e-8, 9.6e-8).
// Measured now: rows 8.8e-9 at N = 12, then the round-off floor 1e-14 N^2 (3.2e-12 at 18,
// 7.8e-12 at 28); the critical point's 2.7e-9 at N = 12, then at the floor.
TEST(WavenumberCurve, RayleighBenardEstimatesFallWithN) {
  const rayleigh_benard::RayleighBenard problem;
  WavenumberCurveOptions o;
  o.solve_for = "Ra";
  o.K = 3.1;
  o.K_min = 2;
  o.K_max = 4.5;
  const std::vector<double> p = {1700.0, 1.0};
  const int mu = problem.param_index("Ra");
  double previous = HUGE_VAL;
  for (int N : {12, 18, 28}) {
    const Grid g = make_chebyshev_grid(N);
    const WavenumberCurve c = trace_wavenumber_curve(problem, g, p, o);
    ASSERT_TRUE(c.complete) << c.message;
    double rows = 0;
    for (const FixedKError& e : estimate_wavenumber_curve_errors(problem, g, p, mu, c)) rows = std::max(rows, e.error);
    const PointErrors crit = estimate_point_errors(problem, g, c.critical, mu);
    std::printf("N = %d: rows %.2g, critical point %.2g (Ra %.2g, k %.2g, frequency %.2g, speed %.2g)\n", N, rows,
                crit.largest(), crit.mu, crit.K, crit.omega, crit.speed);
    if (N == 12) {
      EXPECT_LT(rows, 3e-8);
    } else {
      EXPECT_LE(rows, 10 * eigenvalue_floor(g)) << N;
    }
    if (N == 18) EXPECT_LT(rows, previous / 100);  // the floor grows with N after that
    // N = 12 is not converged (the critical Ra 1.7e-9 off against N = 18's, estimate 2.7e-9).
    EXPECT_LE(crit.largest(), N == 12 ? 1e-8 : 10 * eigenvalue_floor(g)) << N;
    previous = rows;
  }
}
