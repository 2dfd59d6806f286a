// Error estimates of neutral points (neutral_errors.hpp) against their true errors: the same
// point converged on a much finer grid (Chebyshev N = 96; docs/accuracy.md: the critical
// widths at nubar = 0.15 converge to 5e-11 there). Each estimate must bound its true error and
// be within a factor 100 of it (issue 10, item 5).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "base_fixture.hpp"
#include "neutral/neutral/neutral_errors.hpp"

using namespace nc;
using namespace nc::granular;

namespace {

const GranularChannel problem;

struct Case {
  const char* name;
  double nubar, width, K, e_w;
  Symmetry s;
  Grid grid;
  int param = -1;  // a corner of the extreme-case suite: this parameter at `value`
  double value = 0;
};

// The critical width of one branch at fixed nubar (bordered Newton, K optimal): estimate on the
// case's grid against the value on Chebyshev N = 96 from the same guess.
void expect_bounds(const Case& c) {
  SCOPED_TRACE(c.name);
  std::vector<double> p = nc::testing::granular_params(c.nubar, c.width, c.e_w);
  if (c.param >= 0) p[c.param] = c.value;
  const NeutralPoint np = solve_critical_point(problem, c.grid, p, kWidth, c.K, &c.s);
  ASSERT_TRUE(np.converged) << np.message;
  const PointErrors e = estimate_point_errors(problem, c.grid, np, kWidth);
  const NeutralPoint fine = solve_critical_point(problem, make_chebyshev_grid(96), np.p, kWidth, np.K, &c.s);
  ASSERT_TRUE(fine.converged) << fine.message;
  const double true_mu = std::abs(np.mu - fine.mu) / fine.mu, true_K = std::abs(np.K - fine.K) / fine.K;
  std::printf("%s: width %.10f (N = 96: %.10f), estimate %.2e, true %.2e; K %.8f estimate %.2e true %.2e\n", c.name,
              np.mu, fine.mu, e.mu, true_mu, np.K, e.K, true_K);
  EXPECT_GE(e.mu, true_mu);
  EXPECT_LE(e.mu, 100 * true_mu);
  EXPECT_GE(e.K, true_K);
  EXPECT_LE(e.K, 100 * true_K);
}

}  // namespace

// Point A's nubar (0.15), the symmetric branch (critical width 28.665166 at e_w = 0.5,
// docs/accuracy.md): Chebyshev N = 32 is 2.7e-7 off.
TEST(NeutralErrors, CriticalWidthChebyshev32PointAWall05) {
  expect_bounds({"A S e_w 0.5 cheb 32", 0.15, 28.7, 0.62, 0.5, Symmetry::Symmetric, make_chebyshev_grid(32)});
}
TEST(NeutralErrors, CriticalWidthChebyshev32PointAWall097) {
  expect_bounds({"A S e_w 0.97 cheb 32", 0.15, 28.7, 0.62, 0.97, Symmetry::Symmetric, make_chebyshev_grid(32)});
}
// Point C's antisymmetric branch at nubar 0.15 (39.22112586, K = 4.2347; N = 48 3.0e-8 off).
TEST(NeutralErrors, CriticalWidthChebyshev48PointCAntisymmetric) {
  expect_bounds({"C A e_w 0.5 cheb 48", 0.15, 39, 4.0, 0.5, Symmetry::Antisymmetric, make_chebyshev_grid(48)});
}
// Corners of the extreme-case suite (docs/accuracy.md, critical widths at nubar 0.15 unless
// named): dilute (nubar 0.01: 140.233, K 0.935), e_p = 0.5 (6.694, K 1.07), e_w = 0 (28.497,
// K 0.632), e_w = 1 (30.072, K 0.357), phi' = 1 (28.750, K 0.629), each at Chebyshev N = 32.
TEST(NeutralErrors, CriticalWidthAtTheCornersChebyshev32) {
  const Grid g = make_chebyshev_grid(32);
  expect_bounds({"nubar 0.01", 0.01, 140.2, 0.935, 0.5, Symmetry::Symmetric, g});
  expect_bounds({"e_p 0.5", 0.15, 6.69, 1.07, 0.5, Symmetry::Symmetric, g, kEp, 0.5});
  expect_bounds({"e_w 0", 0.15, 28.5, 0.632, 0.0, Symmetry::Symmetric, g});
  expect_bounds({"e_w 1", 0.15, 30.07, 0.357, 1.0, Symmetry::Symmetric, g});
  expect_bounds({"phi' 1", 0.15, 28.75, 0.629, 0.5, Symmetry::Symmetric, g, kPhi, 1.0});
}
// 4th-order finite differences, N = 80: 28.6695, 1.5e-4 off (docs/accuracy.md).
TEST(NeutralErrors, CriticalWidthFd4N80PointAWall05) {
  expect_bounds({"A S e_w 0.5 fd4 80", 0.15, 28.7, 0.62, 0.5, Symmetry::Symmetric, make_fd_grid(80, 4)});
}
TEST(NeutralErrors, CriticalWidthFd4N80PointAWall097) {
  expect_bounds({"A S e_w 0.97 fd4 80", 0.15, 28.7, 0.62, 0.97, Symmetry::Symmetric, make_fd_grid(80, 4)});
}

// The long-wave row where figure 6's A branch hands over to the long-wave branch (nubar
// 0.3044402832, width 62.20158181 at N = 64, docs/validation.md): there the a2 = 0 curve is
// steep in the width (it falls to 34.9 by nubar 0.3144), so the width at fixed nubar is
// sensitive, and figure 6's largest estimate (2.9e-5) is this row's. Against N = 128.
TEST(NeutralErrors, LongWaveRowAtTheSwitchBoundsItsTrueError) {
  const std::vector<double> p = nc::testing::granular_params(0.3044402832, 62.20158181, 0.5);
  const Grid g64 = make_chebyshev_grid(64);
  NeutralPointChecker on64(problem, g64, p, kWidth, true), check(problem, g64, p, kWidth),
      on128(problem, make_chebyshev_grid(128), p, kWidth, true);
  const double c1 = 7.526;  // the row's kinematic wave speed (figure 6 at N = 64): picks the mass mode
  const CheckedPoint a = on64.long_wave(0, p, c1);
  ASSERT_TRUE(a.converged) << a.message;
  std::vector<double> q = p;
  q[kWidth] = a.mu;
  const CheckedPoint b = check.long_wave(0, q, c1), t = on128.long_wave(0, q, c1);
  ASSERT_TRUE(b.converged) << b.message;
  ASSERT_TRUE(t.converged) << t.message;
  const double estimate = check_error(g64, a.mu, b.mu), true_error = std::abs(a.mu - t.mu) / t.mu;
  std::printf("long-wave at the switch: width N = 64 %.10f, 96 %.10f, 128 %.10f; estimate %.2e, true %.2e\n", a.mu, b.mu,
              t.mu, estimate, true_error);
  EXPECT_GE(estimate, true_error);
  EXPECT_LE(estimate, 100 * true_error);
}

// A long-wave row (a2 = 0) on 4th-order finite differences, N = 64: figure 6's row at nubar
// 0.3959132059 (Chebyshev N = 64: width 18.68693975, its own estimate 4.6e-11, so the true
// width to 1e-9; kinematic speed c1 = -0.0141 picks the mass mode). fd's width there is off by
// 1e-4 to 1e-3 (fd 4 at N = 64, docs/accuracy.md's base-state errors at B: 4.8e-4 to 8.8e-3).
// Measured: fd N = 64 18.68777929, N = 96 18.68710086; estimate 1.8e-4, true 4.5e-5.
TEST(NeutralErrors, LongWaveRowFd4N64BoundsItsTrueError) {
  const double truth = 18.68693975;
  const std::vector<double> p = nc::testing::granular_params(0.3959132059, truth, 0.5);
  const Grid fd = make_fd_grid(64, 4);
  NeutralPointChecker on_fd(problem, fd, p, kWidth, true), check(problem, fd, p, kWidth);
  const CheckedPoint a = on_fd.long_wave(0, p, -0.0141);
  ASSERT_TRUE(a.converged) << a.message;
  std::vector<double> q = p;
  q[kWidth] = a.mu;
  const CheckedPoint b = check.long_wave(0, q, -0.0141);
  ASSERT_TRUE(b.converged) << b.message;
  const double estimate = check_error(fd, a.mu, b.mu), true_error = std::abs(a.mu - truth) / truth;
  std::printf("long-wave fd4: width N = 64 %.10f, 96 %.10f (Chebyshev %.8f); estimate %.2e, true %.2e\n", a.mu, b.mu, truth,
              estimate, true_error);
  EXPECT_GE(estimate, true_error);
  EXPECT_LE(estimate, 100 * true_error);
}
