// The long-wave expansion of the mass mode (include/neutral/stability/long_wave.hpp): against
// closed forms (advection-diffusion, Taylor dispersion), against the dense (QZ) eigenvalue at
// small K, against the kinematic wave speed d(flux)/d(nubar), and its convergence in N.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

#include "base_fixture.hpp"
#include "neutral/stability/long_wave.hpp"
#include "neutral/stability/spectrum.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel gc;

// u_tau + U(Y) u_X = D u_XX + u_YY on Y in [-1/2, 1/2], u_Y = 0 at the walls, by Chebyshev
// collocation on the whole grid: L(K) = D2 - i K U - K^2 D, wall rows D1 (zero in B).
Pencil scalar_transport(int N, const std::function<double(double)>& U, double D) {
  const Grid g = make_chebyshev_grid(N);
  const int n = N + 1;
  Pencil P;
  P.L0 = g.D2.cast<cd>();
  P.L1 = Eigen::MatrixXcd::Zero(n, n);
  P.L2 = Eigen::MatrixXcd::Zero(n, n);
  P.B = Eigen::MatrixXd::Identity(n, n);
  for (int i = 1; i < N; ++i) {
    P.L1(i, i) = cd(0, -U(g.y(i)));
    P.L2(i, i) = -D;
  }
  for (int i : {0, N}) {
    P.L0.row(i) = g.D1.row(i).cast<cd>();
    P.B(i, i) = 0;
  }
  return P;
}

cd dense_nearest(const Pencil& P, double K, cd target) {
  return nearest_eigenpair(generalized_eigen(P.L(K), P.B.cast<cd>(), false, false), target).omega;
}

ClassPencil symmetric_pencil(const BaseSystem& sys, const BaseState& st) {
  return restrict_to_class(linearize(sys, st), sys.problem(), sys.grid().N, Symmetry::Symmetric);
}

// The class eigenvector of the physical (resolution-checked) symmetric mode nearest 0 at a
// small K: q0 + O(K), which picks the mass mode's branch out of L0's two null vectors.
Eigen::VectorXcd mass_mode_vector(const DispersionRelation& d, double K) {
  const auto ms = d.modes(K, Symmetry::Symmetric, 10, true);
  const Mode* best = &ms.at(0);
  for (const auto& m : ms)
    if (std::abs(m.omega) < std::abs(best->omega)) best = &m;
  return d.pencil(Symmetry::Symmetric).restrict_rows.cast<cd>() * best->q;
}

LongWaveExpansion granular_expansion(int N, double nubar, double width, double e_w, int order = 4) {
  const StabilityPoint pt(gc, make_chebyshev_grid(N), granular_params(nubar, width, e_w));
  const Eigen::VectorXcd g = mass_mode_vector(pt.dispersion(), 0.005);
  return long_wave_expansion(pt.dispersion().pencil(Symmetry::Symmetric).pencil, order, &g);
}
}  // namespace

// Uniform advection: the mass mode is u = 1 with Omega = -i c K - D K^2 exactly, so w1 = -i c,
// w2 = -D, w3 = w4 = 0 and every qk (k >= 1) vanishes: to round-off.
TEST(LongWave, AdvectionDiffusionIsExact) {
  const double c = 2.5, D = 0.7;
  const LongWaveExpansion e = long_wave_expansion(scalar_transport(24, [&](double) { return c; }, D));
  EXPECT_EQ(e.null_dimension, 1);
  EXPECT_LT(e.null_residual, 1e-14);
  EXPECT_LT(std::abs(e.w[1] - cd(0, -c)), 1e-12 * c);
  EXPECT_LT(std::abs(e.w[2] - cd(-D, 0)), 1e-12 * c);
  EXPECT_LT(std::abs(e.w[3]), 1e-11 * c);
  EXPECT_LT(std::abs(e.w[4]), 1e-10 * c);
  EXPECT_NEAR(e.c1, c, 1e-12 * c);
  EXPECT_NEAR(e.a2, -D, 1e-12 * c);
}

// Taylor dispersion by the shear U = a Y^2: w1 = -i <U> = -i a/12, and
// w2 = -D - <f'^2> with f'' = U - <U>, f' = 0 at the walls: f' = a (Y^3/3 - Y/12),
// <f'^2> = a^2 / 7560. With a = 24, D = 0.5: w1 = -2i, w2 = -0.5 - 576/7560. The polynomial
// qk are exact on the grid, so both to round-off; a4 (no closed form here) against the dense
// eigenvalue: Re Omega / K^2 - a2 - a4 K^2 = a6 K^4 + ..., so the remainder falls 16-fold per
// halving of K (measured 16.2 and 16.1 from K = 2 to 0.5, remainders -5.4e-6, -3.4e-7,
// -2.1e-8; at smaller K the QZ round-off, about 1e-14 / K^2 here, takes over).
TEST(LongWave, TaylorDispersionMatchesClosedFormAndDenseEigenvalue) {
  const double a = 24, D = 0.5;
  const Pencil P = scalar_transport(32, [&](double y) { return a * y * y; }, D);
  const LongWaveExpansion e = long_wave_expansion(P, 4);
  EXPECT_EQ(e.null_dimension, 1);
  EXPECT_LT(std::abs(e.w[1] - cd(0, -a / 12)), 1e-12 * a);
  EXPECT_NEAR(e.a2, -D - a * a / 7560, 1e-12 * a);
  EXPECT_LT(e.parity_defect, 1e-12);
  double remainder[3];
  const double Ks[3] = {2, 1, 0.5};
  for (int k = 0; k < 3; ++k) {
    const double K = Ks[k];
    const cd om = dense_nearest(P, K, long_wave_omega(e, K));
    remainder[k] = om.real() / (K * K) - e.a2 - e.a4 * K * K;
  }
  std::printf("[ long-wave ] Taylor: a2 %.15g a4 %.10g; remainders %.3e %.3e %.3e\n", e.a2, e.a4, remainder[0], remainder[1],
              remainder[2]);
  EXPECT_NEAR(remainder[0] / remainder[1], 16.0, 0.5);
  EXPECT_NEAR(remainder[1] / remainder[2], 16.0, 0.5);
}

// The expansion's derivative (LongWaveSeries::derivative) against Taylor dispersion's closed
// form: w1 = -i a/12 and a2 = -D - a^2/7560 (above), so dw1/da = -i/12, da2/da = -2a/7560,
// da2/dD = -1, dw1/dD = 0. The pencil is linear in a (L1) and in D (L2), so the difference of
// two pencils is its exact derivative. The qk are polynomials the grid holds exactly: round-off,
// 1e-12. a4 has no closed form here: against Richardson on central differences in a (steps
// 1e-2, 5e-3, remainder O(h^4)), to 1e-8.
TEST(LongWave, DerivativeMatchesTaylorDispersionClosedForm) {
  const double a = 24, D = 0.5;
  auto pencil = [](double av, double Dv) { return scalar_transport(32, [&](double y) { return av * y * y; }, Dv); };
  auto difference = [](const Pencil& x, const Pencil& y) {
    Pencil d = x;
    d.L0 -= y.L0, d.L1 -= y.L1, d.L2 -= y.L2, d.B -= y.B;
    return d;
  };
  const LongWaveSeries s(pencil(a, D), 4);
  const std::vector<cd> da = s.derivative(difference(pencil(1, D), pencil(0, D)));
  const std::vector<cd> dD = s.derivative(difference(pencil(a, 1), pencil(a, 0)));
  ASSERT_EQ(da.size(), 5u);
  EXPECT_LT(std::abs(da[1] - cd(0, -1.0 / 12)), 1e-12);
  EXPECT_NEAR(da[2].real(), -2 * a / 7560, 1e-12);
  EXPECT_LT(std::abs(dD[1]), 1e-12);
  EXPECT_NEAR(dD[2].real(), -1.0, 1e-12);
  EXPECT_EQ(s.derivative(difference(pencil(1, D), pencil(0, D)), 2).size(), 3u);
  auto a4_at = [&](double av) { return long_wave_expansion(pencil(av, D), 4).a4; };
  const double h = 1e-2;
  const double d1 = (a4_at(a + h) - a4_at(a - h)) / (2 * h), d2 = (a4_at(a + h / 2) - a4_at(a - h / 2)) / h;
  const double fd = (4 * d2 - d1) / 3;
  std::printf("[ long-wave ] Taylor: da4/da exact %.12g, Richardson %.12g\n", da[4].real(), fd);
  EXPECT_NEAR(da[4].real(), fd, 1e-8 * std::abs(fd));
}

// A pencil without a conserved quantity is refused: u = 0 at the walls (Dirichlet) leaves L0
// regular, no mode has Omega(0) = 0. With two null vectors and no guess the choice is refused
// too; long_wave_branches gives both: at point B (N = 32) the mass mode's w1 = +0.5575i
// (c1 = -0.5575, d(flux)/d(nubar) < 0 above the flux maximum) and the grid-scale density
// mode's -2.48i (it moves with N: -2.49i at N = 64).
TEST(LongWave, RefusesMissingNullVectorAndAmbiguousBranch) {
  Pencil P = scalar_transport(16, [](double) { return 1.0; }, 1.0);
  for (int i : {0, 16}) P.L0.row(i) = Eigen::RowVectorXcd::Unit(17, i);
  EXPECT_THROW(long_wave_expansion(P), std::runtime_error);

  const BaseSystem sys(gc, make_chebyshev_grid(32));
  const BaseState st = solve_base_state(sys, granular_params(0.40, 33.3, 0.5));
  const Pencil G = symmetric_pencil(sys, st).pencil;
  EXPECT_THROW(long_wave_expansion(G), std::runtime_error);
  EXPECT_THROW(long_wave_expansion(G, 4, nullptr, 1), std::runtime_error);  // wrong dimension
  const auto branches = long_wave_branches(G, 4);
  ASSERT_EQ(branches.size(), 2u);
  EXPECT_EQ(branches[0].null_dimension, 2);
  EXPECT_NEAR(branches[0].c1, -0.557513, 1e-5);
  EXPECT_NEAR(branches[1].c1, 2.48111, 1e-4);
  EXPECT_NEAR(branches[0].a2, 31.4704, 1e-3);
  // A branch's q0 passed back as the guess picks that branch again.
  const LongWaveExpansion again = long_wave_expansion(G, 4, &branches[0].q[0], 2);
  EXPECT_NEAR(again.a2, branches[0].a2, 1e-10 * std::abs(branches[0].a2));
  EXPECT_GT(again.overlap, 1 - 1e-12);
}

// Point B (nubar 0.40, width 33.3, e_w 0.5), N = 64. L0 has two null vectors in the symmetric
// class (the mass mode and the grid-scale density mode of the wall-row variant 0); the mass
// mode's eigenvector at K = 0.005 picks its branch (overlap 0.99999). The other branch has
// w1 = -2.49i (speed +2.49 at N = 64, -2.48i at N = 32: it moves with N) and is the one the
// resolution check rejects. Against the QZ eigenvalue of the same pencil:
// Re Omega / K^2 = a2 + a4 K^2 + a6 K^4 + ... The order-4 truncation agrees to O(K^4)
// relative, with the expansion's own a6 (7.46e6) as the constant: |remainder| <= 1.05 |a6| K^4
// (measured 0.98, 0.94, 0.79 of it at K = 0.005, 0.01, 0.02: a8 K^6, a8 = -5.1e9, accounts
// for the rest). The order-8 series agrees with the dense eigenvalue to 5e-8 (growth) and 1e-7
// (speed) at K = 0.005, 1.2e-5 and 2.3e-5 at 0.01, 2.4e-3 and 4.9e-3 at 0.02: the remainder
// a10 K^8 of a series that converges only for K below about sqrt(|a4 / a6|) = 0.04. Bounds:
// twice those. The speed the same way: -Im Omega / K = c1 + c3 K^2 + c5 K^4 + ...
TEST(LongWave, PointBAgreesWithDenseEigenvalueToOrderK4) {
  const StabilityPoint pt(gc, make_chebyshev_grid(64), granular_params(0.40, 33.3, 0.5));
  const DispersionRelation& d = pt.dispersion();
  const Pencil& P = d.pencil(Symmetry::Symmetric).pencil;
  const Eigen::VectorXcd guess = mass_mode_vector(d, 0.005);
  const LongWaveExpansion e = long_wave_expansion(P, 8, &guess);
  EXPECT_EQ(e.null_dimension, 2);
  EXPECT_GT(e.overlap, 0.999);
  EXPECT_LT(e.null_residual, 1e-13);
  EXPECT_LT(e.parity_defect, 1e-8);
  std::printf("[ long-wave ] point B N 64: c1 %.12g a2 %.12g c3 %.10g a4 %.10g a6 %.6g (other branch w1 %.6g%+.6gi)\n", e.c1, e.a2,
              e.c3, e.a4, e.w[6].real(), e.w1_branches[1 - e.branch].real(), e.w1_branches[1 - e.branch].imag());
  const double a6 = e.w[6].real(), c5 = -e.w[5].imag();
  const double Ks[3] = {0.005, 0.01, 0.02}, growth_tol[3] = {1e-7, 2.4e-5, 5e-3}, speed_tol[3] = {2e-7, 5e-5, 1e-2};
  for (int k = 0; k < 3; ++k) {
    const double K = Ks[k];
    const cd om = dense_nearest(P, K, long_wave_omega(e, K));
    const double growth = om.real() / (K * K), speed = -om.imag() / K;
    const double rg = growth - e.a2 - e.a4 * K * K, rs = speed - e.c1 - e.c3 * K * K;
    const cd full = long_wave_omega(e, K);
    const double g8 = (om.real() - full.real()) / (e.a2 * K * K), s8 = (om.imag() - full.imag()) / (e.c1 * K);
    std::printf("[ long-wave ] K %.3f: Re Omega/K^2 %.12g, a2 + a4 K^2 %.12g (rel %.2e, /(a6 K^4) %.4f); speed %.12g, c1 + c3 K^2 "
                "%.12g (rel %.2e, /(c5 K^4) %.4f); order 8: growth %.2e, speed %.2e\n",
                K, growth, e.a2 + e.a4 * K * K, rg / e.a2, rg / (a6 * std::pow(K, 4)), speed, e.c1 + e.c3 * K * K, rs / e.c1,
                rs / (c5 * std::pow(K, 4)), g8, s8);
    EXPECT_LT(std::abs(rg), 1.05 * std::abs(a6) * std::pow(K, 4)) << "K " << K;
    EXPECT_LT(std::abs(rs), 1.05 * std::abs(c5) * std::pow(K, 4)) << "K " << K;
    EXPECT_LT(std::abs(g8), growth_tol[k]) << "K " << K;
    EXPECT_LT(std::abs(s8), speed_tol[k]) << "K " << K;
  }
  // Cost of one call: one LU of size 133 with the null dimension given, one more (size 132,
  // singular) when it is searched for.
  // The best of 5 batches of 10 (the machine is shared).
  for (int hint : {0, 2}) {
    double best = HUGE_VAL;
    for (int batch = 0; batch < 5; ++batch) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < 10; ++i) (void)long_wave_expansion(P, 4, &e.q[0], hint);
      const auto t1 = std::chrono::steady_clock::now();
      best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count() / 10);
    }
    std::printf("[ long-wave ] one call at N 64, null dimension %s: %.2f ms\n", hint ? "given" : "searched", best);
  }
  const LongWaveExpansion h = long_wave_expansion(P, 8, &e.q[0], 2);
  for (int k = 1; k <= 8; ++k) EXPECT_LT(std::abs(h.w[k] - e.w[k]), 1e-9 * std::abs(e.w[k])) << "w" << k;
}

// c1 is the kinematic wave speed d(flux)/d(nubar) at fixed width (the existing check of the
// dense long-wave speed, LongWaveSpeedIsTheKinematicWaveSpeed, does the same from a LOCA
// continuation and a Richardson extrapolation in K to 1e-4). Here c1 is exact in K, so the
// flux derivative is taken to fourth order from warm-started base solves at nubar +- h, +- 2h
// (h = 1e-3: truncation h^4 f^(5) / 30, round-off 1e-12 / h): at point B and at
// (0.25, 40, e_w 0.97), N = 64. Measured: c1 -0.557506610722 vs -0.557506616540 (1.0e-8) and
// 7.46840703808 vs 7.46840717630 (1.9e-8), the size of the base solves' Newton tolerance (1e-10)
// over 12 h. Bound 1e-7 relative.
TEST(LongWave, SpeedIsTheKinematicWaveSpeed) {
  struct Pt { double nubar, width, e_w; };
  for (Pt p : {Pt{0.40, 33.3, 0.5}, Pt{0.25, 40, 0.97}}) {
    const int N = 64;
    const BaseSystem sys(gc, make_chebyshev_grid(N));
    const BaseState st = solve_base_state(sys, granular_params(p.nubar, p.width, p.e_w));
    const double h = 1e-3;
    double f[5];
    for (int j = -2; j <= 2; ++j) {
      const BaseState sj = solve_base_state_from(sys, granular_params(p.nubar + j * h, p.width, p.e_w), st);
      f[j + 2] = nc::testing::summary_value(sys, sj, "flux");
    }
    const double kinematic = (f[0] - 8 * f[1] + 8 * f[3] - f[4]) / (12 * h);
    const LongWaveExpansion e = granular_expansion(N, p.nubar, p.width, p.e_w);
    std::printf("[ long-wave ] (%.2f, %.1f, %.2f): c1 %.12g, d(flux)/d(nubar) %.12g, rel %.2e\n", p.nubar, p.width, p.e_w, e.c1,
                kinematic, (e.c1 - kinematic) / kinematic);
    EXPECT_NEAR(e.c1, kinematic, 1e-7 * std::abs(kinematic));
  }
}

// a2 converges in N: N = 64 against 96 (the check grid's 1.5 N). Measured (N = 48, 64, 96):
// point B 31.4701375670, 31.4701383656, 31.4701383586 (64 vs 96: 2e-10);
// (0.35, 25, 0.5) 1.19416666169, 1.19416665694, 1.19416665789 (8e-10);
// (0.40, 33.3, 0.97) 54.6177800784, 54.6177808685, 54.6177807798 (1.6e-9);
// (0.25, 40, 0.97) -15.4717381708, -15.4718620617, -15.4718622873 (1.5e-8).
// Bound 1e-7 relative (the resolution check's own tolerance is 1e-4).
TEST(LongWave, A2ConvergesInN) {
  struct Pt { double nubar, width, e_w; };
  for (Pt p : {Pt{0.40, 33.3, 0.5}, Pt{0.35, 25, 0.5}, Pt{0.25, 40, 0.97}}) {
    const LongWaveExpansion e64 = granular_expansion(64, p.nubar, p.width, p.e_w);
    const LongWaveExpansion e96 = granular_expansion(96, p.nubar, p.width, p.e_w);
    std::printf("[ long-wave ] (%.2f, %.1f, %.2f): a2 N 64 %.12g, N 96 %.12g (rel %.1e); a4 %.10g, %.10g; c1 %.12g, %.12g\n", p.nubar,
                p.width, p.e_w, e64.a2, e96.a2, (e64.a2 - e96.a2) / e96.a2, e64.a4, e96.a4, e64.c1, e96.c1);
    EXPECT_NEAR(e64.a2, e96.a2, 1e-7 * std::abs(e96.a2));
    EXPECT_NEAR(e64.a4, e96.a4, 1e-6 * std::abs(e96.a4));
    EXPECT_NEAR(e64.c1, e96.c1, 1e-8 * std::abs(e96.c1));
  }
}

namespace {
// The width at which the mass mode's long-wave growth coefficient a2 vanishes (the long-wave
// neutral point), and the width at which the dense growth at K = Kp vanishes (the probe the
// tracer uses), at fixed nubar and e_w, by secant iterations on full base solves (warm-started),
// the branch followed by the last q0.
struct NeutralWidths { double a2_zero, probe_zero, series_zero, a4; int solves; };
NeutralWidths long_wave_neutral_widths(int N, double nubar, double e_w, double w0, double w1, double Kp) {
  const BaseSystem sys(gc, make_chebyshev_grid(N));
  BaseState warm = solve_base_state(sys, granular_params(nubar, w0, e_w));
  Eigen::VectorXcd q0;
  {
    const StabilityPoint pt(gc, make_chebyshev_grid(N), granular_params(nubar, w0, e_w));
    q0 = mass_mode_vector(pt.dispersion(), 0.005);
  }
  int solves = 0;
  double a4 = 0;
  // kind 0: a2; 1: the dense Re Omega(Kp) / Kp^2; 2: the order-8 series' Re Omega(Kp) / Kp^2.
  auto eval = [&](double width, int kind) {
    warm = solve_base_state_from(sys, granular_params(nubar, width, e_w), warm);
    ++solves;
    const Pencil P = symmetric_pencil(sys, warm).pencil;
    const LongWaveExpansion e = long_wave_expansion(P, 8, &q0);
    q0 = e.q[0];
    a4 = e.a4;
    EXPECT_LT(e.semisimple, 10.0);
    if (kind == 0) return e.a2;
    if (kind == 2) return long_wave_growth(e, Kp) / (Kp * Kp);
    return dense_nearest(P, Kp, long_wave_omega(e, Kp)).real() / (Kp * Kp);
  };
  auto secant = [&](int probe) {
    double xa = w0, xb = w1, fa = eval(xa, probe), fb = eval(xb, probe);
    for (int it = 0; it < 30 && std::abs(xb - xa) > 1e-11 * std::abs(xb); ++it) {
      const double xc = xb - fb * (xb - xa) / (fb - fa);
      xa = xb, fa = fb;
      xb = xc, fb = eval(xb, probe);
    }
    return xb;
  };
  NeutralWidths r;
  r.a2_zero = secant(0);
  eval(r.a2_zero, 0);
  r.a4 = a4;
  r.probe_zero = secant(1);
  r.series_zero = secant(2);
  r.solves = solves;
  return r;
}
}  // namespace

// nubar = 0.35, e_w = 0.5: the width where a2 = 0 against the width where the dense
// Re Omega(K = 0.01) = 0 (the tracer's long-wave probe). Re Omega / K^2 = a2 + a4 K^2 + ...
// with a4 = -53.5 there, so the probe's width is off by about -a4 K^2 / (da2/dwidth); the issue
// puts it at about 5e-4 relative. Measured at N = 64 (1.4 s, 34 base solves): a2 = 0 at
// 22.8462964094, Re Omega(0.01) = 0 at 22.8583949445, 5.2956e-4 relative; at N = 32 (0.3 s,
// checked here): 22.8462982621 (8e-8 from N = 64), 22.8583968073, 5.2956e-4. The order-8
// series at K = 0.01 puts the probe's zero within 1.8e-11 of the dense one at N = 32 (4e-10 at
// N = 64, the QZ's round-off there). Bounds: 2e-7 against N = 64, 1% on the offset, 1e-9.
TEST(LongWave, NeutralWidthAgainstProbeAtNubar035) {
  const auto t0 = std::chrono::steady_clock::now();
  const NeutralWidths w = long_wave_neutral_widths(32, 0.35, 0.5, 24, 25, 0.01);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double offset = (w.probe_zero - w.a2_zero) / w.a2_zero;
  std::printf("[ long-wave ] nubar 0.35 N 32: a2 = 0 at width %.12g (a4 %.8g), Re Omega(0.01) = 0 at %.12g, rel %.4e; series "
              "(order 8) at K 0.01 zero at %.12g (vs dense %.2e); %d base solves, %.2f s\n",
              w.a2_zero, w.a4, w.probe_zero, offset, w.series_zero, (w.series_zero - w.probe_zero) / w.probe_zero, w.solves, s);
  EXPECT_NEAR(w.a2_zero, 22.8462964094, 2e-7 * 22.8462964094);
  EXPECT_NEAR(offset, 5.2956e-4, 0.01 * 5.2956e-4);
  EXPECT_NEAR(w.series_zero, w.probe_zero, 1e-9 * w.probe_zero);
}
