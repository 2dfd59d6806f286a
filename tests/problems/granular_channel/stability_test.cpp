// Linear stability of the granular channel flow (section 4 of Wang, Jackson & Sundaresan 1997).
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/continuation/arclength.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel problem;

std::vector<double> k_grid(double a, double b, int n) {
  std::vector<double> k(n);
  for (int i = 0; i < n; ++i) k[i] = a + (b - a) * i / (n - 1);
  return k;
}
}  // namespace

// dOmega/dK from the left and right eigenvectors against a central difference in K.
TEST(GranularStability, AdjointDerivativeMatchesFiniteDifference) {
  const StabilityPoint pt(problem, make_chebyshev_grid(32), granular_params(0.15, 33.3, 0.5));
  const DispersionRelation& d = pt.dispersion();
  for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    const double K = 0.9, h = 1e-5;
    const auto e = d.raw(K, s, true);
    const Mode top = d.modes(K, s, 1)[0];
    const Eigenpair* mine = nullptr;
    for (const auto& x : e)
      if (std::abs(x.omega - top.omega) < 1e-9) mine = &x;
    ASSERT_NE(mine, nullptr);
    const cd dw = d.d_omega_dK(K, s, *mine);
    auto nearest = [&](double k) {
      cd best = 0;
      for (const auto& x : d.raw(k, s)) if (std::abs(x.omega - top.omega) < std::abs(best - top.omega)) best = x.omega;
      return best;
    };
    const cd fd = (nearest(K + h) - nearest(K - h)) / (2 * h);
    EXPECT_LT(std::abs(dw - fd), 1e-6 * std::abs(fd)) << symmetry_code(s) << " " << dw << " vs " << fd;
  }
}

// The dominant eigenvalue at point A converges in N: N = 48, 72 and 96 (Chebyshev) agree to
// 1e-7 relative (measured: 1e-9).
TEST(GranularStability, EigenvaluesConvergeInN) {
  cd w[3];
  int k = 0;
  for (int N : {48, 72, 96}) {
    const StabilityPoint pt(problem, make_chebyshev_grid(N), granular_params(0.15, 33.3, 0.5));
    w[k++] = pt.dispersion().modes(0.68, Symmetry::Symmetric, 1)[0].omega;
  }
  EXPECT_LT(std::abs(w[1] - w[2]), 1e-7 * std::abs(w[2]));
  EXPECT_LT(std::abs(w[0] - w[2]), 1e-7 * std::abs(w[2]));
}

// Long waves: mass is the only conserved quantity, so one symmetric eigenvalue tends to 0 as
// K -> 0 with speed the kinematic wave speed d(nubar ubar)/d(nubar) at fixed width, here from
// the LOCA continuation of the base state in nubar (as in figure 5). Below the flux maximum
// (nubar = 0.15, 0.3) the waves go down the channel; above it (nubar = 0.5; the maximum is
// near 0.385 at width 33.3) they go up. Extrapolated long-wave speed vs the kinematic speed:
// 1e-4 relative (measured 1e-5).
TEST(GranularStability, LongWaveSpeedIsTheKinematicWaveSpeed) {
  const Grid grid = make_chebyshev_grid(32);
  const BaseSystem sys(problem, grid);
  for (double nubar : {0.15, 0.3, 0.5}) {
    // Steps of at most 5e-4 in nubar keep the quadratic fit's error (h^2 times the third
    // derivative of the flux, over 6) below 1e-5.
    std::vector<double> p = granular_params(nubar - 0.002, 33.3, 0.5);
    const BaseState start = solve_base_state(sys, p);
    ArclengthOptions o;
    o.parameter = "nubar";
    o.start = nubar - 0.002;
    o.stop = nubar + 0.002;
    o.initial_step = 0.0005;
    o.max_step = 0.0005;
    o.tolerance = 1e-9;
    const ArclengthResult r = continue_arclength(sys, start.x, start.p, o);
    ASSERT_TRUE(r.finished) << r.message;
    // Flux along the branch; derivative from the quadratic through the three points nearest nubar.
    std::vector<std::pair<double, double>> pts;
    for (const auto& c : r.points) {
      BaseState st;
      st.x = c.x;
      st.p = p;
      st.p[kNubar] = c.value;
      st.p = sys.with_unknowns(st.x, st.p);
      pts.push_back({c.value, nc::testing::summary_value(sys, st, "flux")});
    }
    std::sort(pts.begin(), pts.end(), [&](auto a, auto b) { return std::abs(a.first - nubar) < std::abs(b.first - nubar); });
    const double x0 = pts[0].first, x1 = pts[1].first, x2 = pts[2].first;
    const double y0 = pts[0].second, y1 = pts[1].second, y2 = pts[2].second;
    const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1), a = (d12 - d01) / (x2 - x0);
    const double kinematic = d01 + a * (2 * nubar - x0 - x1);

    // The mass mode: Omega = -i c1 K + a2 K^2 - i c3 K^3 + ..., so its speed is c1 + c3 K^2;
    // Richardson extrapolation from K and K/2 removes the K^2 term (c3 is large near packing:
    // about 1e3 at nubar = 0.5).
    const StabilityPoint pt(problem, grid, granular_params(nubar, 33.3, 0.5));
    auto mass_mode = [&](double K) {
      Mode best;
      bool found = false;
      for (const auto& m : pt.dispersion().modes(K, Symmetry::Symmetric, 10))
        if (!found || std::abs(m.omega) < std::abs(best.omega)) best = m, found = true;
      EXPECT_TRUE(found);
      return best;
    };
    const double K = 0.005;
    const Mode m1 = mass_mode(K), m2 = mass_mode(K / 2);
    EXPECT_LT(std::abs(m1.omega), 2.0 * K * std::abs(kinematic));  // tends to 0 with K
    const double c1 = (4 * m2.speed() - m1.speed()) / 3;
    EXPECT_NEAR(c1, kinematic, 1e-4 * std::abs(kinematic)) << "nubar " << nubar;
    const Mode* mass = &m2;
    if (nubar > 0.4) EXPECT_LT(mass->speed(), 0.0) << "above the flux maximum long waves travel up";
    else EXPECT_GT(mass->speed(), 0.0);
  }
}

// The paper's dominant modes (section 4 and figure 14's caption), read off figures: K within
// 15%, speed within 10%, growth within 10% where the text gives it. N = 64 (at point C the
// antisymmetric mode needs it: at N = 48 it moves by 4e-4 against N = 72 and is rejected).
struct PaperMode { double nubar, width, e_w, K; char symmetry; double speed, growth; };
class PaperDominantModes : public ::testing::TestWithParam<PaperMode> {};

TEST_P(PaperDominantModes, MatchTheFigures) {
  const PaperMode m = GetParam();
  const StabilityPoint pt(problem, make_chebyshev_grid(64), granular_params(m.nubar, m.width, m.e_w));
  const Maximum best = dominant_mode(pt.dispersion(), k_grid(0.3 * m.K, 2.2 * m.K, 12));
  EXPECT_EQ(symmetry_code(best.mode.symmetry), m.symmetry);
  EXPECT_NEAR(best.mode.K, m.K, 0.15 * m.K);
  if (m.speed > 0) EXPECT_NEAR(best.mode.speed(), m.speed, 0.10 * m.speed);
  if (m.growth > 0) EXPECT_NEAR(best.mode.growth(), m.growth, 0.10 * m.growth);
  EXPECT_GT(best.mode.growth(), 0.0) << "points A, B and C are unstable";
}

INSTANTIATE_TEST_SUITE_P(
    Section4, PaperDominantModes,
    ::testing::Values(PaperMode{0.15, 33.3, 0.5, 0.68, 'S', 7.0, 0},   // A, text: speed about 7
                      PaperMode{0.15, 33.3, 0.97, 0.52, 'S', 0, 0},    // A, source wall
                      PaperMode{0.40, 33.3, 0.5, 0.13, 'S', 0, 0},     // B
                      PaperMode{0.40, 33.3, 0.97, 0.17, 'S', 0, 0},    // B, source wall
                      PaperMode{0.15, 66, 0.5, 3.97, 'A', 10.8, 1.9},  // C: growth 1.9, speed 10.8
                      PaperMode{0.15, 66, 0.97, 4.77, 'A', 0, 0}));    // C, source wall

// Point A: the least stable mode turns antisymmetric near K = 2.2 (15%); point B: growth of
// the dominant mode below 0.3.
TEST(GranularStability, PointASwitchesClassNearK22) {
  const StabilityPoint pt(problem, make_chebyshev_grid(48), granular_params(0.15, 33.3, 0.5));
  double lo = 1.5, hi = 3.0;  // symmetric least stable at 1.5, antisymmetric at 3 (bisection)
  EXPECT_EQ(least_stable(pt.dispersion(), lo).symmetry, Symmetry::Symmetric);
  EXPECT_EQ(least_stable(pt.dispersion(), hi).symmetry, Symmetry::Antisymmetric);
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (least_stable(pt.dispersion(), mid).symmetry == Symmetry::Symmetric ? lo : hi) = mid;
  }
  EXPECT_NEAR(lo, 2.2, 0.15 * 2.2);
}

// Issue 10, item 3: no mode lost silently. fd (order 4) at N = 64, point A, e_w = 0.5: the
// dominant mode's eigenvalue moves by 1.6e-4 of |Omega| against the check grid N = 96, above the
// 1e-4 confirmation tolerance, so the old filter dropped it and every mode below K = 1.26 (14
// rows of 240, a stable verdict: growth -0.0020 at K = 1.24). Now it is kept, flagged
// unconfirmed, and carries its error; it must agree with Chebyshev N = 64 (growth 0.0800095 at
// K = 0.6818, speed 7.1726, to 1e-9 there) within that error, and the error must stay within a
// factor 100 of the true one (measured: growth 0.079638 +- 3.9e-3 against a true 3.7e-4; K
// 0.68001 +- 6.9e-3 against 1.8e-3; fd's error_factor is 5 for order 4).
TEST(GranularStability, CoarseFdKeepsTheDominantModeWithinItsError) {
  const auto p = granular_params(0.15, 33.3, 0.5);
  const auto Ks = k_grid(0.05, 4, 40);  // figure7.yaml's scan
  const StabilityPoint fd(problem, make_fd_grid(64, 4), p, true);
  const StabilityPoint cheb(problem, make_chebyshev_grid(64), p);
  const Mode a = dominant_mode(fd.dispersion(), Ks).mode, b = dominant_mode(cheb.dispersion(), Ks).mode;
  const MaximumErrors e = maximum_errors(fd.dispersion(), a);
  EXPECT_EQ(a.symmetry, Symmetry::Symmetric);
  EXPECT_EQ(b.symmetry, Symmetry::Symmetric);
  EXPECT_FALSE(a.confirmed);
  EXPECT_TRUE(b.confirmed);
  const double dg = std::abs(a.growth() - b.growth()), dK = std::abs(a.K - b.K), ds = std::abs(a.speed() - b.speed());
  EXPECT_LE(dg, e.growth_absolute) << a.growth() << " against " << b.growth();
  EXPECT_LE(dK, e.K * a.K) << a.K << " against " << b.K;
  EXPECT_LE(ds, e.speed * a.speed()) << a.speed() << " against " << b.speed();
  EXPECT_LT(e.growth_absolute, 100 * dg);
  EXPECT_LT(e.K * a.K, 100 * dK);
  // Every K of the scan has modes in both classes again (the old filter left none below 1.26).
  for (double K : Ks)
    for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) EXPECT_FALSE(fd.dispersion().modes(K, s, 3).empty()) << K;
}
