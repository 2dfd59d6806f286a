// Neutral points by the bordered system and curves traced by LOCA, against the brute-force
// dominant growth rate (full spectra over K, bisection on its sign): the independent check.
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/neutral/brute_force.hpp"
#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/neutral/neutral_system.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::geometric_K;
using nc::testing::granular_params;
using nc::testing::nubar_trace;

namespace {
const GranularChannel problem;
}  // namespace

// Newton on (Re g, Im g, Re dOmega/dK) converges quadratically: started from the dominant mode
// at (0.15, 33.3), once the residual is below 1e-3 each step squares it (constant below 1e3),
// down to 1e-10.
TEST(NeutralSystem, BorderedNewtonConvergesQuadratically) {
  const Grid g = make_chebyshev_grid(32);
  const auto p = granular_params(0.15, 33.3, 0.5);
  const NeutralPoint np = solve_critical_point(problem, g, p, kWidth, 0.68);
  ASSERT_TRUE(np.converged) << np.message;
  const auto& r = np.residuals;
  for (double x : r) std::cout << x << " ";
  std::cout << "\n";
  int checked = 0;
  for (size_t k = 0; k + 1 < r.size(); ++k) {
    if (r[k] > 1e-3 || r[k + 1] < 1e-12) continue;
    EXPECT_LT(r[k + 1], 1e3 * r[k] * r[k]) << r[k] << " -> " << r[k + 1];
    ++checked;
  }
  EXPECT_GE(checked, 1);
  EXPECT_LT(r.back(), 1e-10);
  // The neutral point: the brute-force dominant growth changes sign there.
  auto q = p;
  q[kWidth] = np.mu * (1 - 1e-3);
  EXPECT_LT(dominant_growth(problem, g, q, geometric_K(0.05, 6, 16)).mode.growth(), 0.0);
  q[kWidth] = np.mu * (1 + 1e-3);
  EXPECT_GT(dominant_growth(problem, g, q, geometric_K(0.05, 6, 16)).mode.growth(), 0.0);
}

// The parameter column (the pencil's change along the base tangent applied by back-substitution
// with the evaluation's LU) against F at the moved pencil with its own LU: both are one-sided
// differences with h = 1e-7 relative, so they agree to about h times the curvature of F in the
// parameter, far below Newton's needs. Off the neutral point (width 2% above it), in the width
// and in nubar.
TEST(NeutralSystem, SubstitutedParameterColumnMatchesTheMovedPencilsLU) {
  const Grid g = make_chebyshev_grid(32);
  const auto p = granular_params(0.15, 33.3, 0.5);
  const StabilityPoint pt(problem, g, p);
  const Mode m = least_stable(pt.dispersion(), 0.68);
  const auto raw = pt.dispersion().raw(0.68, m.symmetry, true);
  const Eigenpair& start = nearest_eigenpair(raw, m.omega);
  NeutralSystem ns(problem, g, p, kWidth, m.symmetry);
  ns.set_borders(start.right, start.left);
  const NeutralPoint np = ns.solve(Eigen::Vector3d(m.omega.imag(), 0.68, 33.3));
  ASSERT_TRUE(np.converged) << np.message;
  const Eigen::Vector3d z(np.omega, np.K, 1.02 * np.mu);
  const NeutralEvaluation e = ns.evaluate(z);
  for (int k : {kWidth, kNubar}) {
    const Eigen::Vector3d lu = ns.parameter_column_by_moved_lu(z, e, k), sub = ns.parameter_column(z, e, k);
    EXPECT_GT(lu.norm(), 1e-6) << "parameter " << k;
    EXPECT_LT((lu - sub).norm(), 1e-5 * lu.norm()) << "parameter " << k << ": " << lu.transpose() << " vs " << sub.transpose();
  }
}

// The bordered Jacobian (every column by back-substitution with the evaluation's LU: omega and
// K exact, the width along the base tangent) against central differences of F with fresh
// evaluations (h = 1e-5 relative: truncation about 1e-10 of F's second derivative, round-off
// 1e-11 / 1e-5 = 1e-6 of F), off the neutral point (2% wider, omega and K shifted), both classes'
// dominant branches at (0.15, 33.3), N = 32: agreement to 1e-5 of the column's size.
TEST(NeutralSystem, JacobianMatchesCentralDifferencesOfF) {
  const Grid g = make_chebyshev_grid(32);
  const auto p = granular_params(0.15, 33.3, 0.5);
  const StabilityPoint pt(problem, g, p);
  for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    const Mode m = least_stable(pt.dispersion(), 0.68, &s);
    const auto raw = pt.dispersion().raw(0.68, s, true);
    const Eigenpair& start = nearest_eigenpair(raw, m.omega);
    NeutralSystem ns(problem, g, p, kWidth, s);
    ns.set_borders(start.right, start.left);
    const Eigen::Vector3d z(1.01 * m.omega.imag(), 0.7, 1.02 * 33.3);
    const Eigen::Matrix3d J = ns.jacobian(z, ns.evaluate(z));
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-5 * std::max(1.0, std::abs(z(j)));
      Eigen::Vector3d zp = z, zm = z;
      zp(j) += h, zm(j) -= h;
      const Eigen::Vector3d fd = (ns.evaluate(zp).F - ns.evaluate(zm).F) / (2 * h);
      EXPECT_GT(fd.norm(), 1e-8) << "column " << j;
      EXPECT_LT((J.col(j) - fd).norm(), 1e-5 * fd.norm())
          << symmetry_code(s) << " column " << j << ": " << J.col(j).transpose() << " vs " << fd.transpose();
    }
  }
}

// The traced boundary (nubar 0.08 -> 0.16, the symmetric finite-K branch) against bisection
// on the brute-force dominant growth rate at three traced nubar: widths agree to 1e-4 relative.
TEST(NeutralCurve, TracedBoundaryMatchesBruteForceBisection) {
  const Grid g = make_chebyshev_grid(32);
  const TraceOptions o = nubar_trace(0.08, 0.16, 15, 45, 0.08, 0.02, 20);
  const NeutralCurve curve = trace_neutral_curve(problem, g, granular_params(0.1, 30, 0.5), o);
  ASSERT_TRUE(curve.complete) << curve.message;
  ASSERT_GE(curve.points.size(), 4u);
  EXPECT_TRUE(curve.switches.empty());
  for (size_t i : {size_t(0), curve.points.size() / 2, curve.points.size() - 1}) {
    const CurvePoint& pt = curve.points[i];
    auto p = granular_params(pt.along, pt.mu, 0.5);
    const double W = critical_by_bisection(problem, g, p, kWidth, pt.mu * 0.98, pt.mu * 1.02, o.K_grid, 2e-5);
    EXPECT_NEAR(pt.mu, W, 1e-4 * W) << "nubar " << pt.along;
    EXPECT_EQ(pt.symmetry, Symmetry::Symmetric);
    EXPECT_FALSE(pt.long_wave);
  }
}

// Across the symmetric -> antisymmetric switch of figure 6 (nubar = 0.2451 at N = 64): one
// switch is recorded, at the codimension-2 point where both branches are neutral: the largest
// growth of each class, maximised in K near the recorded K, within 1e-6 of zero, and the two
// branches' widths equal to 1e-6 relative there. The antisymmetric hump near K = 5 is born
// between nubar 0.235 and 0.241 (no competitor at the start): the audit at 0.26 finds it
// unstable, and the trace restarts from the audit at 0.235 with it (regula falsi on its growth
// at the traced point).
TEST(NeutralCurve, SwitchPointHasBothModesNeutral) {
  const Grid g = make_chebyshev_grid(64);
  // 40 K (spacing factor 1.19): with 20 the antisymmetric hump near K = 4.95 falls between
  // grid points, the safety net sees it late and the switch is recorded 1 in width too far.
  const TraceOptions o = nubar_trace(0.235, 0.26, 35, 60, 0.025, 0.01, 40);
  const NeutralCurve curve = trace_neutral_curve(problem, g, granular_params(0.24, 45, 0.5), o);
  ASSERT_TRUE(curve.complete) << curve.message;
  ASSERT_EQ(curve.switches.size(), 1u);
  const BranchSwitch& sw = curve.switches[0];
  EXPECT_EQ(sw.from_symmetry, Symmetry::Symmetric);
  EXPECT_EQ(sw.to_symmetry, Symmetry::Antisymmetric);
  const StabilityPoint pt(problem, g, granular_params(sw.along, sw.mu, 0.5));
  for (auto [s, K] : {std::pair{sw.from_symmetry, sw.K_from}, std::pair{sw.to_symmetry, sw.K_to}}) {
    const Maximum m = maximise_growth(pt.dispersion(), s, 0.8 * K, K, 1.25 * K, 1e-6);
    EXPECT_LT(std::abs(m.mode.growth()), 1e-6) << symmetry_code(s) << " at K = " << m.mode.K;
  }
  // The boundary is continuous through the switch: both branches give the same width there.
  for (const auto& pt2 : curve.points)
    if (std::abs(pt2.along - sw.along) < 1e-12 && pt2.branch == sw.from_branch)
      EXPECT_NEAR(pt2.mu, sw.mu, 1e-6 * sw.mu);
}

// The A -> long-wave switch of figure 6 (N = 64), solved as the codimension-2 point where the
// antisymmetric hump is neutral at its optimal K and the mass mode's a2 = 0. Checked
// independently of the tracer's own conditions: the A hump's largest growth by Brent on QZ
// spectra (resolution-checked) within 1e-6 of zero, and a2 from the dense mass-mode eigenvalue
// at three small K (Richardson on Re Omega / K^2 = a2 + a4 K^2 + a6 K^4: a4 is -7e4 there, which
// is why the old probe at K = 0.01 put the switch at 0.3065, where a2 = 7.1) within 1e-4 of zero.
TEST(NeutralCurve, LongWaveSwitchIsWhereA2VanishesWithTheHumpNeutral) {
  const Grid g = make_chebyshev_grid(64);
  const TraceOptions o = nubar_trace(0.30, 0.31, 50, 75, 0.01, 0.005, 40);
  const NeutralCurve curve = trace_neutral_curve(problem, g, granular_params(0.30, 60, 0.5), o);
  ASSERT_TRUE(curve.complete) << curve.message;
  ASSERT_EQ(curve.switches.size(), 1u);
  const BranchSwitch& sw = curve.switches[0];
  EXPECT_EQ(sw.from_symmetry, Symmetry::Antisymmetric);
  EXPECT_TRUE(sw.long_wave_to);
  std::cout << "A -> long-wave switch at nubar " << sw.along << ", width " << sw.mu << "\n";
  const StabilityPoint pt(problem, g, granular_params(sw.along, sw.mu, 0.5));
  const Maximum m = maximise_growth(pt.dispersion(), Symmetry::Antisymmetric, 0.8 * sw.K_from, sw.K_from, 1.25 * sw.K_from, 1e-7);
  EXPECT_LT(std::abs(m.mode.growth()), 1e-6) << "A hump growth " << m.mode.growth();
  // Re Omega / K^2 = a2 + a4 K^2 + a6 K^4 at K = 5e-4, 1e-3, 2e-3, both terms eliminated
  // (Richardson twice). Smaller K do not help: QZ's round-off on Re Omega (5e-12 measured,
  // between two runs at one point) over K^2 = 6e-8 is 8e-5 at K = 2.5e-4, which is what the
  // earlier two-point check at 2.5e-4 / 5e-4 read (-2.4e-5 once, -1.1e-4 another time). At the
  // switch point the three-point value is 1.9e-5, the expansion's a2 -7.9e-8.
  double f[3];
  int k = 0;
  for (double K : {5e-4, 1e-3, 2e-3}) {
    const auto modes = pt.dispersion().modes(K, Symmetry::Symmetric, 8);
    ASSERT_FALSE(modes.empty());
    const Mode* mass = &modes[0];
    for (const auto& x : modes)
      if (std::abs(x.omega) < std::abs(mass->omega)) mass = &x;
    f[k++] = mass->omega.real() / (K * K);
  }
  const double r0 = (4 * f[0] - f[1]) / 3, r1 = (4 * f[1] - f[2]) / 3;
  const double a2 = (16 * r0 - r1) / 15;
  std::cout << "dense a2 at the switch: " << a2 << " (Re Omega/K^2: " << f[0] << ", " << f[1] << ", " << f[2] << ")\n";
  EXPECT_LT(std::abs(a2), 1e-4);  // 1e-4: five times the round-off estimate above
  // The long-wave rows carry K = 0 and the kinematic wave speed.
  for (const auto& p : curve.points)
    if (p.long_wave) {
      EXPECT_EQ(p.K, 0.0);
      EXPECT_TRUE(std::isfinite(p.speed));
    }
}


// e_p = 1 (elastic particles): no boundary below width 40 for nubar 0.1-0.2 (the paper: stable
// at every width tried). The tracer reports it as a result (complete, no rows, a note) after
// following every competitor at mu_max along the range; the brute-force dominant growth at
// width 40 is negative at both ends and in the middle (measured about -1e-3, N = 24).
TEST(NeutralCurve, NoBoundaryInTheWindowIsAResult) {
  const Grid g = make_chebyshev_grid(24);
  const TraceOptions o = nubar_trace(0.1, 0.2, 10, 40, 0.05, 0.02, 12);
  auto p = granular_params(0.1, 40, 0.5);
  p[problem.param_index("e_p")] = 1.0;
  const NeutralCurve curve = trace_neutral_curve(problem, g, p, o);
  EXPECT_TRUE(curve.complete) << curve.message;
  EXPECT_TRUE(curve.points.empty());
  EXPECT_NE(curve.note.find("no boundary in the window"), std::string::npos) << curve.note;
  for (double nubar : {0.1, 0.15, 0.2}) {
    p[kNubar] = nubar;
    EXPECT_LT(dominant_growth(problem, g, p, o.K_grid).mode.growth(), 0) << "nubar " << nubar;
  }
}

// The source wall's limit e_w = 1 starts on a steep long-wave branch (width 23.56 at nubar 0.05,
// 22.17 at 0.06, N = 64), where LOCA's one-unknown corrector wandered off. Traced from 0.05 to
// 0.07 at N = 32: every row is long-wave, consecutive rows are within max_step, and at the last
// row the width agrees with bisection on the brute-force growth (K from 0.01: it differs from
// a2 = 0 by a4 K^2 / (da2/dwidth), about 1e-4 relative here) to 1e-3.
TEST(NeutralCurve, SteepLongWaveStartAtTheElasticWall) {
  const Grid g = make_chebyshev_grid(32);
  const TraceOptions o = nubar_trace(0.05, 0.07, 15, 40, 0.05, 0.01, 16);
  const NeutralCurve curve = trace_neutral_curve(problem, g, granular_params(0.05, 40, 1.0), o);
  ASSERT_TRUE(curve.complete) << curve.message;
  ASSERT_GE(curve.points.size(), 3u);
  for (size_t i = 0; i < curve.points.size(); ++i) {
    EXPECT_TRUE(curve.points[i].long_wave) << "row " << i;
    if (i) EXPECT_LE(curve.points[i].along - curve.points[i - 1].along, o.max_step + 1e-12);
  }
  const CurvePoint& last = curve.points.back();
  EXPECT_NEAR(last.along, 0.07, 1e-12);
  const double W = critical_by_bisection(problem, g, granular_params(last.along, last.mu, 1.0), kWidth, 0.97 * last.mu,
                                         1.03 * last.mu, o.K_grid, 1e-5);
  std::cout << "e_w = 1, nubar 0.07: traced " << last.mu << ", bisection " << W << "\n";
  EXPECT_NEAR(W, last.mu, 1e-3 * last.mu);
}

// e_p = 0.9 at N = 48, traced from nubar 0.24 to 0.26 (one audit at each end). The A hump near
// K = 4.6 turns unstable below the S boundary near 0.2506 (growth +0.45 at 0.2574, width 40.98,
// brute force at N = 48). Its competitor's follow was lost on the way and kept its old K, so the
// audit at 0.26 took the scan's hump for the one followed and missed the crossing: the trace
// stayed S to 0.26. With the audit refreshing followed humps, the switch is found where the
// whole trace from 0.05 puts it (0.2505804 at N = 48, 0.2505813 at N = 64), and both modes are
// neutral there (Brent on QZ spectra: the A hump's largest growth within 1e-6 of zero).
TEST(NeutralCurve, AuditCatchesAHumpWhoseFollowWasLost) {
  const Grid g = make_chebyshev_grid(48);
  TraceOptions o = nubar_trace(0.24, 0.26, 15, 60, 0.02, 0.01, 30);
  auto p = granular_params(0.24, 60, 0.5);
  p[problem.param_index("e_p")] = 0.9;
  const NeutralCurve curve = trace_neutral_curve(problem, g, p, o);
  ASSERT_TRUE(curve.complete) << curve.message;
  ASSERT_EQ(curve.switches.size(), 1u);
  const BranchSwitch& sw = curve.switches[0];
  EXPECT_EQ(sw.from_symmetry, Symmetry::Symmetric);
  EXPECT_EQ(sw.to_symmetry, Symmetry::Antisymmetric);
  EXPECT_NEAR(sw.along, 0.2505804, 2e-6);
  auto q = p;
  q[kNubar] = sw.along;
  q[kWidth] = sw.mu;
  const StabilityPoint pt(problem, g, q);
  const Maximum m = maximise_growth(pt.dispersion(), Symmetry::Antisymmetric, 0.8 * sw.K_to, sw.K_to, 1.25 * sw.K_to, 1e-7);
  EXPECT_LT(std::abs(m.mode.growth()), 1e-6) << "A hump growth " << m.mode.growth();
}

// A family over the wall and the material (issue 9), none of them a scene's case: (e_w, e_p) =
// (0.8, 0.92) and (1, 0.93), traced from nubar 0.05 to 0.35 at N = 48. Every
// switch, and the first and last rows, lie on the brute-force boundary: the dominant growth
// over the whole K grid (QZ spectra, both classes, N = 64) is negative 0.2% below the traced
// width and positive 0.2% above it. Measured at N = 48, e_w = 1: long wave -> S 0.13286, S -> A 0.23666,
// A -> long wave 0.30435 (width 51.303). Coarser grids fail this family: at N = 32 an extra
// A -> A switch appears at (0.6, 0.95) and A -> long wave is 4% lower in width; at N = 40 the
// tracer's brute force refuses the A hump near K = 5 as unresolved, and (1, 0.93)
// stops at the A -> long-wave switch, where a2 falls with the width on N = 40
// (TracerRobustness.LongWaveBranchAtTheElasticWallStopsWhereLongWavesGrowBelowIt). (0.6, 0.95)
// at N = 48 completes since session 6 (docs/validation.md).
TEST(NeutralCurve, FamilyOverWallAndMaterialLiesOnTheBruteForceBoundary) {
  const Grid g = make_chebyshev_grid(48);
  // The brute force on N = 64: on 48 its strict spurious-mode check (1e-4 against 1.5 N)
  // refuses the A hump near K = 5 as unresolved at the S -> A switch; the tracer keeps it,
  // unconfirmed, and 64 resolves it.
  const Grid check = make_chebyshev_grid(64);
  struct Case { double e_w, e_p; };
  for (const Case& cs : {Case{0.8, 0.92}, Case{1.0, 0.93}}) {
    const TraceOptions o = nubar_trace(0.05, 0.35, 8, 60, 0.1, 0.02, 30);
    auto p = granular_params(0.05, 33.3, cs.e_w);
    p[problem.param_index("e_p")] = cs.e_p;
    const NeutralCurve curve = trace_neutral_curve(problem, g, p, o);
    ASSERT_TRUE(curve.complete) << "e_w " << cs.e_w << ": " << curve.message;
    // e_w = 1 starts on the long-wave branch (as figure 6 at e_w = 1): one switch more, first.
    const size_t lw = cs.e_w == 1.0 ? 1 : 0;
    ASSERT_EQ(curve.switches.size(), 2u + lw) << "e_w " << cs.e_w;
    if (lw) EXPECT_TRUE(curve.switches[0].long_wave_from);
    EXPECT_EQ(curve.switches[lw].to_symmetry, Symmetry::Antisymmetric);
    EXPECT_TRUE(curve.switches[lw + 1].long_wave_to);
    std::vector<std::pair<double, double>> checks = {{curve.points.front().along, curve.points.front().mu},
                                                     {curve.points.back().along, curve.points.back().mu}};
    for (const BranchSwitch& s : curve.switches) checks.push_back({s.along, s.mu});
    for (const auto& [along, mu] : checks) {
      auto q = p;
      q[kNubar] = along;
      q[kWidth] = mu * (1 - 2e-3);
      EXPECT_LT(dominant_growth(problem, check, q, o.K_grid).mode.growth(), 0.0) << "e_w " << cs.e_w << ", nubar " << along << ", width " << q[kWidth];
      q[kWidth] = mu * (1 + 2e-3);
      EXPECT_GT(dominant_growth(problem, check, q, o.K_grid).mode.growth(), 0.0) << "e_w " << cs.e_w << ", nubar " << along << ", width " << q[kWidth];
    }
  }
}
