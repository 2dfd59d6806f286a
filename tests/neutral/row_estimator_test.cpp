// The rows' gradients and error estimates computed beside the trace (row_estimator.hpp)
// against the same computed after it (curve_gradients, estimate_curve_errors).
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/core/parallel_cases.hpp"
#include "neutral/neutral/row_estimator.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel problem;

std::vector<int> figure6_parameters() {
  std::vector<int> k = {kNubar};
  for (int j : gradient_parameters(problem)) k.push_back(j);
  return k;
}

// Figure 6's sink wall at N = 32 from nubar 0.09 to 0.11 (9 rows, finite K, no audit that
// restarts): BoundaryGradient.EveryRowOfATraceMatchesDifferences's trace.
struct ShortTrace {
  Grid g = make_chebyshev_grid(32);
  std::vector<double> p = granular_params(0.1, 30, 0.5);
  TraceOptions o = nc::testing::nubar_trace(0.09, 0.11, 15, 45, 0.02, 0.02, 20);
};

// Both results of one estimator fed by the trace's own events, on `threads` threads.
RowEstimator::Result beside(const ShortTrace& t, int threads, NeutralCurve& curve, int& row_events) {
  const int before = case_threads();
  set_case_threads(threads);
  RowEstimator e(problem, t.g, t.p, t.o, figure6_parameters());
  TraceOptions o = t.o;
  row_events = 0;
  o.on_update = [&](const NeutralCurve& c, TraceEvent ev) {
    row_events += ev == TraceEvent::Row;
    e.update(c, ev);
  };
  curve = trace_neutral_curve(problem, t.g, t.p, o);
  RowEstimator::Result r = e.finish(curve);
  set_case_threads(before);
  return r;
}
}  // namespace

// Each strand is given the rows j, j + 2, ... in the order the serial functions' strands take
// them, from the same seed: where no row was discarded or replaced, the numbers are theirs, bit
// for bit, on one thread and on two.
TEST(RowEstimator, BesideTheTraceEqualsAfterIt) {
  const ShortTrace t;
  for (int threads : {1, 2}) {
    NeutralCurve curve;
    int rows = 0;
    const RowEstimator::Result r = beside(t, threads, curve, rows);
    ASSERT_TRUE(curve.complete) << curve.message;
    ASSERT_EQ(static_cast<size_t>(rows), curve.points.size()) << "a row was replaced: the comparison below would not hold";
    ASSERT_GE(curve.points.size(), 4u);
    const auto grads = curve_gradients(problem, t.g, t.p, kNubar, kWidth, curve, figure6_parameters());
    const CurveErrors err = estimate_curve_errors(problem, t.g, t.p, t.o, curve);
    ASSERT_EQ(r.gradients.size(), grads.size());
    for (size_t i = 0; i < grads.size(); ++i) {
      ASSERT_EQ(r.gradients[i].dmu_dp.size(), grads[i].dmu_dp.size());
      for (size_t j = 0; j < grads[i].dmu_dp.size(); ++j)
        EXPECT_EQ(r.gradients[i].dmu_dp[j], grads[i].dmu_dp[j]) << threads << " threads, row " << i << ", parameter " << j;
      EXPECT_EQ(r.errors.rows[i], err.rows[i]) << threads << " threads, row " << i;
      EXPECT_EQ(r.errors.rows_K[i], err.rows_K[i]) << threads << " threads, row " << i;
    }
    EXPECT_EQ(r.errors.largest, err.largest);
    EXPECT_EQ(r.errors.check_N, err.check_N);
    EXPECT_GT(r.gradient_cpu, 0);
    EXPECT_GT(r.errors.seconds, 0);
  }
}

// A row a strand was given and that the trace then replaced (a discard or a switch: same index,
// other values) is not used for the final curve. Fed by hand: rows 2 and 3 first with the
// width 1% high, then cut back (Discard) and given again as traced; the last two rows given
// only with the width 1% high, so finish() must do them itself. The strands' warm starts went
// through the wrong rows, so the numbers agree with the serial ones to the Newton's tolerance,
// not bit for bit; one thread and two still bit for bit.
TEST(RowEstimator, ARowReplacedIsDoneAgain) {
  const ShortTrace t;
  const NeutralCurve curve = trace_neutral_curve(problem, t.g, t.p, t.o);
  ASSERT_TRUE(curve.complete) << curve.message;
  ASSERT_GE(curve.points.size(), 6u);
  const auto grads = curve_gradients(problem, t.g, t.p, kNubar, kWidth, curve, figure6_parameters());
  const CurveErrors err = estimate_curve_errors(problem, t.g, t.p, t.o, curve);
  RowEstimator::Result r[2];
  for (int threads : {1, 2}) {
    const int before = case_threads();
    set_case_threads(threads);
    RowEstimator e(problem, t.g, t.p, t.o, figure6_parameters());
    NeutralCurve fed;
    for (size_t i = 0; i < 4; ++i) {
      fed.points.push_back(curve.points[i]);
      if (i >= 2) fed.points.back().mu *= 1.01;
      e.update(fed, TraceEvent::Row);
    }
    fed.points.resize(2);
    e.update(fed, TraceEvent::Discard);
    for (size_t i = 2; i < curve.points.size(); ++i) {
      fed.points.push_back(curve.points[i]);
      if (i + 2 >= curve.points.size()) fed.points.back().mu *= 1.01;
      e.update(fed, TraceEvent::Row);
    }
    r[threads - 1] = e.finish(curve);
    set_case_threads(before);
  }
  for (size_t i = 0; i < grads.size(); ++i) {
    for (size_t j = 0; j < grads[i].dmu_dp.size(); ++j) {
      EXPECT_EQ(r[0].gradients[i].dmu_dp[j], r[1].gradients[i].dmu_dp[j]) << "row " << i << ", parameter " << j;
      // The rows' Newton polishes to |F| <= 1e-11 from warm starts that differ: 1e-7 relative
      // (a wrong row's number would be off by about 1%).
      EXPECT_NEAR(r[0].gradients[i].dmu_dp[j], grads[i].dmu_dp[j], 1e-7 * std::abs(grads[i].dmu_dp[j]) + 1e-9)
          << "row " << i << ", parameter " << j;
    }
    EXPECT_EQ(r[0].errors.rows[i], r[1].errors.rows[i]) << "row " << i;
    // Estimates of 1e-7 .. 1e-5 from differences of re-converged values: to 1e-3 of themselves
    // or the check's own round-off floor (1e-10).
    EXPECT_NEAR(r[0].errors.rows[i], err.rows[i], 1e-3 * err.rows[i] + 1e-10) << "row " << i;
  }
}
