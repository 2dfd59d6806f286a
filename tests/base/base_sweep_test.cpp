// The base sweep as an engine call (base_sweep.hpp), without the scene.
#include <gtest/gtest.h>

#include <cmath>

#include "neutral/base/base_sweep.hpp"
#include "plane_poiseuille/plane_poiseuille.hpp"

using namespace nc;

// Plane Poiseuille flow, U = 1 - 4 Y^2 whatever Re: continued in Re from 1000 to 3000 (steps at
// most 500), the mean velocity is 2/3 at every point, the last point lands on 3000 exactly,
// and each error estimate is at the round-off floor (the profile is a polynomial the grid holds).
TEST(BaseSweep, PlanePoiseuilleInReHoldsItsMeanVelocity) {
  const poiseuille::PlanePoiseuille problem;
  const BaseSystem system(problem, make_chebyshev_grid(16)), check(problem, make_chebyshev_grid(24));
  const int re = problem.param_index("Re");
  const std::vector<SweepPoint> pts = base_sweep(system, check, {2000.0}, re, 1000, 3000, 500);
  ASSERT_GE(pts.size(), 5u);  // 2000 in steps of at most 500
  EXPECT_EQ(pts.front().p[re], 1000);
  EXPECT_NEAR(pts.back().p[re], 3000, 1e-9);
  for (const SweepPoint& pt : pts) {
    EXPECT_NEAR(sweep_value(problem, pt, "ubar"), 2.0 / 3, 1e-12) << pt.p[re];
    EXPECT_NEAR(sweep_value(problem, pt, "u_center"), 1, 1e-12) << pt.p[re];
    ASSERT_EQ(pt.errors.size(), pt.summary.size());
    for (double e : pt.errors) EXPECT_LT(e, 1e-9) << pt.p[re];
  }
}

// The peak of samples of y = 2 - (x - 0.33)^2 at x = 0, 0.1, ..., 1: the parabola through the
// largest sample and its neighbours is the curve itself, so its vertex is (0.33, 2) to
// round-off; the error is the largest estimate of those three samples (0.3 at x = 0.4).
TEST(BaseSweep, PeakIsTheVertexThroughTheLargestSample) {
  const poiseuille::PlanePoiseuille problem;
  std::vector<SweepPoint> pts;
  for (int i = 0; i <= 10; ++i) {
    const double x = 0.1 * i;
    pts.push_back({{x}, {{"y", 2 - (x - 0.33) * (x - 0.33)}}, {i == 4 ? 0.3 : 0.01 * i}});
  }
  const SweepPeak pk = sweep_peak(problem, pts, "Re", "y");
  EXPECT_NEAR(pk.at, 0.33, 1e-12);
  EXPECT_NEAR(pk.value, 2, 1e-12);
  EXPECT_EQ(pk.error, 0.3);
  // A peak at an end of the sweep is that sample itself.
  pts.resize(3);
  const SweepPeak end = sweep_peak(problem, pts, "Re", "y");
  EXPECT_NEAR(end.at, 0.2, 1e-15);
  EXPECT_EQ(end.error, 0.02);
}
