// The tracer off figure 6's defaults (issue 9): each case failed on main before this change, at
// reduced size (a stretch of nubar around the failure, the N that failed). The expected numbers
// are the tracer's own from a trace that did not fail (from nubar 0.05, or a finer N) and the
// brute force (QZ spectra over the whole K grid, both classes), as in
// NeutralCurve.FamilyOverWallAndMaterialLiesOnTheBruteForceBoundary.
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/neutral/brute_force.hpp"
#include "neutral/neutral/neutral_curve.hpp"
#include "neutral/neutral/neutral_errors.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;
using nc::testing::nubar_trace;

namespace {

const GranularChannel problem;

std::vector<double> params(double nubar, double width, double e_w, double e_p) {
  auto p = granular_params(nubar, width, e_w);
  p[kEp] = e_p;
  return p;
}

// The dominant growth over the K grid is negative 0.2% below mu and positive 0.2% above it.
void expect_on_brute_force_boundary(const Grid& g, std::vector<double> p, double along, double mu,
                                    const std::vector<double>& K_grid) {
  p[kNubar] = along;
  p[kWidth] = mu * (1 - 2e-3);
  EXPECT_LT(dominant_growth(problem, g, p, K_grid).mode.growth(), 0.0) << "nubar " << along << ", width " << p[kWidth];
  p[kWidth] = mu * (1 + 2e-3);
  EXPECT_GT(dominant_growth(problem, g, p, K_grid).mode.growth(), 0.0) << "nubar " << along << ", width " << p[kWidth];
}

// A granular trace in nubar from `from` to `to` on Chebyshev N (40 K from 0.01 to 8, width 8-60,
// audits every 0.1), with what made it.
struct Traced {
  Grid g;
  TraceOptions o;
  std::vector<double> p;
  NeutralCurve curve;
};
Traced traced(int N, double from, double to, double e_w, double e_p) {
  Traced t{make_chebyshev_grid(N), nubar_trace(from, to, 8, 60, 0.1, 0.02, 40), params(from, 33.3, e_w, e_p), {}};
  t.curve = trace_neutral_curve(problem, t.g, t.p, t.o);
  return t;
}

// A trace expected to complete with one switch; its switch, or null (the failure reported).
const BranchSwitch* one_switch(const NeutralCurve& curve) {
  EXPECT_TRUE(curve.complete) << curve.message;
  EXPECT_EQ(curve.switches.size(), 1u);
  return curve.complete && curve.switches.size() == 1 ? &curve.switches[0] : nullptr;
}

}  // namespace

// Case 2 of the brief (e_w = 1, e_p = 0.93, N = 40), from nubar 0.29 to 0.35. After the
// A -> long-wave switch at 0.304959 (width 51.6643, as in the trace from 0.05) the long-wave
// step to 0.314959 took a Newton step in ln(width) to width 8e-10, solved a base state there,
// and every later warm start began from it. With its iterates held within half the guess's
// width and on the branch of L0's null space it started on, the step shows what is there: a2
// falls with the width at the switch (long waves grow below it), so the crossing is no
// boundary. The brute force on the same grid agrees: at nubar 0.31 width 36 the dominant growth
// is positive (S, K = 0.033: +6.8e-4), well below the switch's 51.66. The trace stops there
// with that reason, its rows up to the switch kept (main's trace, past the wandering Newton,
// converged on L0's other null vector: kinematic speed 3.87 for the mass mode's 8.2, width
// 48.99 at 0.30996). N = 40 is too coarse here: at N = 48 a2 rises with the width at the
// switch (0.304355 / 51.303) and the long-wave branch falls steeply from it (38.66 at 0.30685),
// traced to the end by the family test.
TEST(TracerRobustness, LongWaveBranchAtTheElasticWallStopsWhereLongWavesGrowBelowIt) {
  const Traced t = traced(40, 0.29, 0.35, 1.0, 0.93);
  const NeutralCurve& curve = t.curve;
  EXPECT_FALSE(curve.complete);
  EXPECT_NE(curve.message.find("long waves growing below it"), std::string::npos) << curve.message;
  ASSERT_EQ(curve.switches.size(), 1u);
  const BranchSwitch& sw = curve.switches[0];
  EXPECT_EQ(sw.from_symmetry, Symmetry::Antisymmetric);
  EXPECT_TRUE(sw.long_wave_to);
  EXPECT_NEAR(sw.along, 0.304959, 2e-6);
  EXPECT_NEAR(sw.mu, 51.6643, 1e-3);
  EXPECT_LE(curve.points.back().along, sw.along + 1e-12);
  auto q = t.p;
  q[kNubar] = 0.31;
  q[kWidth] = 36;
  EXPECT_GT(dominant_growth(problem, t.g, q, t.o.K_grid).mode.growth(), 0.0);
}

// Case 4 of the brief: figure 6 at N = 32, whose error estimate failed at the A -> long-wave
// row (0.303919, 59.7488): on the check grid N = 48 the long-wave curve at that nubar has no
// root near it (a2 < 0 at every width from 55 to 90: the check grid's switch lies at larger
// nubar, and the long-wave curve leaves it nearly vertically). The row's error is now taken at
// its width (the check grid's root in nubar, times the row's slope). Traced from 0.295 to 0.31
// (the same switch as from 0.05: 0.303919, 59.7488), the estimates complete, and the switch's
// estimate is not smaller than its true error: against figure 6's switch at N = 64 (0.3044403,
// 62.20158, docs/validation.md) N = 32's width is 3.9% low.
TEST(TracerRobustness, ErrorEstimateAtASteepLongWaveSwitchRow) {
  const Traced t = traced(32, 0.295, 0.31, 0.5, 0.95);
  const NeutralCurve& curve = t.curve;
  const BranchSwitch* s = one_switch(curve);
  ASSERT_TRUE(s);
  const BranchSwitch& sw = *s;
  EXPECT_TRUE(sw.long_wave_to);
  EXPECT_NEAR(sw.along, 0.303919, 2e-6);
  EXPECT_NEAR(sw.mu, 59.7488, 1e-3);
  CurveErrors e;
  ASSERT_NO_THROW(e = estimate_curve_errors(problem, t.g, t.p, t.o, curve));
  const double true_error = std::abs(sw.mu - 62.20158) / 62.20158;
  std::cout << "N = 32 switch width " << sw.mu << ": estimate " << e.switches[0] << ", true " << true_error << "\n";
  for (size_t i = 0; i < curve.points.size(); ++i) EXPECT_TRUE(std::isfinite(e.rows[i])) << "row " << i;
  EXPECT_GE(e.switches[0], true_error);
}

// Case 5 of the brief: figure 6 started in the middle of the curve. From nubar 0.23 (N = 48)
// the A hump near K = 2.4 was lost at the first LOCA step and the one near K = 5 is born after
// the start (neither is a hump of the scan at (0.23, 42.75)); nobody warned, and the S branch
// was traced on past the switch, to width 84.7 at 0.27 ("complete", no switch: a wrong
// verdict). Now a competitor lost at a row calls an audit there. The switch must be where the
// trace from 0.05 puts it at N = 48: S -> A (K = 4.944) at 0.2451165, width 49.19183.
TEST(TracerRobustness, StartInTheMiddleFindsTheSwitchOfTheWholeTrace) {
  const Traced t = traced(48, 0.23, 0.27, 0.5, 0.95);
  const NeutralCurve& curve = t.curve;
  const BranchSwitch* s = one_switch(curve);
  ASSERT_TRUE(s);
  const BranchSwitch& sw = *s;
  EXPECT_EQ(sw.from_symmetry, Symmetry::Symmetric);
  EXPECT_EQ(sw.to_symmetry, Symmetry::Antisymmetric);
  EXPECT_NEAR(sw.K_to, 4.944, 0.01);
  EXPECT_NEAR(sw.along, 0.2451165, 1e-6);
  EXPECT_NEAR(sw.mu, 49.19183, 1e-4);
  // The brute force on N = 64 (on 48 its spurious-mode check refuses the A hump near K = 5 as
  // unresolved, as in the family test).
  expect_on_brute_force_boundary(make_chebyshev_grid(64), t.p, sw.along, sw.mu, t.o.K_grid);
}

// Figure 6 at N = 32 past its A -> long-wave switch (0.3039): near nubar 0.3102 the mass mode's
// and the grid sawtooth's null branches of L0 coalesce into a complex pair (Re w1 = -3.4e-5 at
// the first such row, 9e-3 a little further; docs/validation.md), so the discrete mass mode
// grows at first order in K and a2 = 0 is no neutral point there. The rows the trace keeps there
// say so (NeutralCurve::warnings, summary.json's "warnings"); at N = 48 no row of the stretch
// has |Re w1| above 1e-9 and none is warned about. Measured (session 12): the N = 32 trace warns
// from nubar 0.310208 and stops at 0.310212 (a4's sign test fails); figure 6's whole range at N
// = 48 and 64, e_w 0.6, 0.8, 0.97, 1 and e_p 0.9 warn nowhere.
TEST(TracerRobustness, LongWaveRowsWhereTheMassModeGrowsAtFirstOrderAreWarnedAbout) {
  const TraceOptions o = nubar_trace(0.295, 0.33, 8, 60, 0.1, 0.02, 40);
  const auto p = granular_params(0.295, 40, 0.5);
  const NeutralCurve coarse = trace_neutral_curve(problem, make_chebyshev_grid(32), p, o);
  ASSERT_EQ(coarse.warnings.size(), 1u) << coarse.message;
  EXPECT_NE(coarse.warnings[0].find("grows at first order in K"), std::string::npos) << coarse.warnings[0];
  EXPECT_NE(coarse.warnings[0].find("nubar = 0.3102"), std::string::npos) << coarse.warnings[0];
  const NeutralCurve fine = trace_neutral_curve(problem, make_chebyshev_grid(48), p, o);
  EXPECT_TRUE(fine.complete) << fine.message;
  EXPECT_TRUE(fine.warnings.empty()) << fine.warnings.front();
}
