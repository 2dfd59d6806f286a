// Issue 10, item 5: the error estimates are honest. At the paper's points A (0.15, 33.3),
// B (0.40, 33.3) and C (0.15, 66), both walls (e_w = 0.5, 0.97), the estimate of each base-state
// summary value (summary_errors: re-converged on 1.5 N) bounds its true error (against
// Chebyshev N = 160) and is within a factor 100 of it; the true error is taken no smaller than
// the round-off floor base_state_floor(N) the estimate is held to. The measured table is in
// docs/accuracy.md ("Error estimates against true errors"); printed here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "base_fixture.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel problem;
struct Point { const char* name; double nubar, width; };
const Point kPoints[] = {{"A", 0.15, 33.3}, {"B", 0.40, 33.3}, {"C", 0.15, 66}};
}  // namespace

TEST(ErrorEstimates, BaseStateBoundsTheTrueErrorWithinFactor100) {
  const BaseSystem ref(problem, make_chebyshev_grid(160));
  for (const Grid& g : {make_chebyshev_grid(48), make_fd_grid(64, 4)}) {
    const BaseSystem s(problem, g), check(problem, check_grid(g));
    for (const Point& pt : kPoints)
      for (double e_w : {0.5, 0.97}) {
        const auto p = granular_params(pt.nubar, pt.width, e_w);
        const BaseState st = solve_base_state(s, p), truth = solve_base_state(ref, p);
        const auto est = summary_errors(s, st, check);
        const auto a = summarize(s, st), b = summarize(ref, truth);
        double worst_ratio = 0, best_ratio = HUGE_VAL, worst_est = 0, worst_true = 0;
        for (size_t k = 0; k < a.size(); ++k) {
          const double t = std::max(std::abs(a[k].second - b[k].second) / std::abs(b[k].second), base_state_floor(g));
          EXPECT_GE(est[k], t) << pt.name << " e_w " << e_w << " " << g.describe() << " " << a[k].first;
          EXPECT_LE(est[k], 100 * t) << pt.name << " e_w " << e_w << " " << g.describe() << " " << a[k].first;
          worst_ratio = std::max(worst_ratio, est[k] / t);
          best_ratio = std::min(best_ratio, est[k] / t);
          if (est[k] > worst_est) worst_est = est[k], worst_true = t;
        }
        std::printf("| %s | %.2f | %s | largest estimate %.2g (true %.2g) | estimate / true %.2g .. %.2g |\n", pt.name, e_w,
                    g.describe().c_str(), worst_est, worst_true, best_ratio, worst_ratio);
      }
  }
}

// The dominant mode's eigenvalue at K = 0.68 (A) and the antisymmetric mode at K = 3.97 (C),
// both walls: Mode::error (checks at 1.5 N and the other wall row) against Chebyshev N = 96, for
// Chebyshev N = 48 and fd order 4 at N = 64; bounded, and within a factor 100 of the true error
// (taken no smaller than the floor eigenvalue_floor(N)).
TEST(ErrorEstimates, EigenvalueBoundsTheTrueErrorWithinFactor100) {
  struct Case { const char* name; double nubar, width, K; Symmetry s; };
  for (const Case& c : {Case{"A", 0.15, 33.3, 0.68, Symmetry::Symmetric}, Case{"B", 0.40, 33.3, 0.68, Symmetry::Symmetric},
                        Case{"C", 0.15, 66, 3.97, Symmetry::Antisymmetric}})
    for (double e_w : {0.5, 0.97}) {
      const auto p = granular_params(c.nubar, c.width, e_w);
      const StabilityPoint ref(problem, make_chebyshev_grid(96), p);
      const Mode truth = ref.dispersion().modes(c.K, c.s, 1).at(0);
      for (const Grid& g : {make_chebyshev_grid(48), make_fd_grid(64, 4)}) {
        const StabilityPoint pt(problem, g, p, true);
        const auto ms = pt.dispersion().modes(c.K, c.s, 3);
        ASSERT_FALSE(ms.empty());
        const Mode& m = ms[0];
        const double t = std::max(std::abs(m.omega - truth.omega) / std::abs(truth.omega), eigenvalue_floor(g));
        std::printf("| %s | %.2f | %s | K = %.2f | Omega %.8f%+.8fi | estimate %.2g | true %.2g | %s |\n", c.name, e_w,
                    g.describe().c_str(), c.K, m.omega.real(), m.omega.imag(), m.error, t, m.confirmed ? "confirmed" : "unconfirmed");
        EXPECT_GE(m.error, t) << c.name << " e_w " << e_w << " " << g.describe();
        EXPECT_LE(m.error, 100 * t) << c.name << " e_w " << e_w << " " << g.describe();
      }
    }
}

// The same at the corners of the extreme-case suite (extreme_cases_test.cpp; one parameter at
// its extreme, the rest at point A, e_w 0.5): summary_errors at Chebyshev N = 48 (128 for
// e_p = 0.5, whose dense core needs it) against N = 160 (256), each value bounded and within a
// factor 100. Printed as docs/accuracy.md tabulates it.
TEST(ErrorEstimates, BaseStateAtTheCornersBoundsTheTrueErrorWithinFactor100) {
  struct Corner { const char* name; int param; double value; int N; };
  for (const Corner& c : {Corner{"nubar 0.01", kNubar, 0.01, 48}, Corner{"nubar 0.6", kNubar, 0.6, 48},
                          Corner{"e_p 0.5", kEp, 0.5, 128}, Corner{"e_p 0.999", kEp, 0.999, 48}, Corner{"e_p 1", kEp, 1.0, 48},
                          Corner{"e_w 0", kEw, 0.0, 48}, Corner{"e_w 1", kEw, 1.0, 48}, Corner{"phi' 0.001", kPhi, 0.001, 48},
                          Corner{"phi' 1", kPhi, 1.0, 48}, Corner{"width 5", kWidth, 5.0, 48}}) {
    auto p = granular_params(0.15, 33.3, 0.5);
    p[c.param] = c.value;
    const Grid g = make_chebyshev_grid(c.N);
    const Grid rg = make_chebyshev_grid(c.N == 48 ? 160 : 256);
    const BaseSystem s(problem, g), check(problem, check_grid(g)), ref(problem, rg);
    const BaseState st = solve_base_state(s, p), truth = solve_base_state(ref, p);
    const auto est = summary_errors(s, st, check);
    const auto a = summarize(s, st), b = summarize(ref, truth);
    double worst_ratio = 0, best_ratio = HUGE_VAL, worst_est = 0, worst_true = 0;
    for (size_t k = 0; k < a.size(); ++k) {
      // A difference inside the reference's own round-off (1e-15 N^2: 2.6e-11 at N = 160) is
      // the reference's, not an error of N = 48: at nubar 0.01 N = 48 is at its floor (2.3e-12),
      // and the difference read 2.3e-12 with Eigen's LU kernels, 8.7e-12 with OpenBLAS's.
      const double diff = std::abs(a[k].second - b[k].second) / std::abs(b[k].second);
      const double t = std::max(diff > base_state_floor(rg) ? diff : 0.0, base_state_floor(g));
      EXPECT_GE(est[k], t) << c.name << " " << a[k].first;
      EXPECT_LE(est[k], 100 * t) << c.name << " " << a[k].first;
      worst_ratio = std::max(worst_ratio, est[k] / t);
      best_ratio = std::min(best_ratio, est[k] / t);
      if (est[k] > worst_est) worst_est = est[k], worst_true = t;
    }
    std::printf("| %s | chebyshev N = %d | %.2g (%.2g) | %.2g .. %.2g |\n", c.name, c.N, worst_est, worst_true, best_ratio,
                worst_ratio);
  }
}

// The dominant mode (a maximum of the growth over K, dominant_mode, and maximum_errors) at the
// paper's points A, B, C for both walls and at two corners of the extreme-case suite (e_w 0,
// phi' 1, the rest at point A): K_error, growth_error_absolute and speed_error at Chebyshev
// N = 48 against the dominant mode of N = 96, each bounded and within a factor 100 of the
// true error (taken no smaller than the floor eigenvalue_floor(N) times the quantity; for the
// growth, times |Omega|). The scan: 16 K from 0.1 to 6, both classes. Printed as
// docs/accuracy.md tabulates it. Before polish_maximum, K at such a flat maximum was Brent's,
// off by about 5e-6 on every grid (the growth's round-off), with K_error the grid's part alone
// (7e-10 at figure 7's N = 64). The grid's part of K_error was the move of the growth
// parabola's vertex between N and 1.5 N: at B, e_w 0.5 (K = 0.135, where 0.5 h / (g'' h^2) is
// 17) the growth's round-off moved it as much as the grid did, and the estimate read 5.6e-9
// against a true 2.4e-8 (speed 1.2e-8 against 1.4e-8); it is now the slope's change
// between the grids over g'' (4.7e-8 there). N = 96 is a converged reference there: its K,
// 0.1354817890, is within 1e-9 of N = 72's, 128's and 160's (0.1354817889, ...886, ...897),
// N = 48's 3.3e-9 below (docs/accuracy.md).
TEST(ErrorEstimates, DominantModeBoundsTheTrueErrorWithinFactor100) {
  struct Case { const char* name; int param; double value, nubar, width, e_w; };
  const Case cases[] = {{"A", -1, 0, 0.15, 33.3, 0.5},     {"A", -1, 0, 0.15, 33.3, 0.97},  {"B", -1, 0, 0.40, 33.3, 0.5},
                        {"B", -1, 0, 0.40, 33.3, 0.97},    {"C", -1, 0, 0.15, 66, 0.5},     {"C", -1, 0, 0.15, 66, 0.97},
                        {"e_w 0", kEw, 0.0, 0.15, 33.3, 0.5}, {"phi' 1", kPhi, 1.0, 0.15, 33.3, 0.5}};
  std::vector<double> Ks;
  for (int k = 0; k < 16; ++k) Ks.push_back(0.1 * std::pow(60.0, k / 15.0));
  const Grid g = make_chebyshev_grid(48);
  for (const Case& c : cases) {
    auto p = granular_params(c.nubar, c.width, c.e_w);
    if (c.param >= 0) p[c.param] = c.value;
    const StabilityPoint pt(problem, g, p, true), ref(problem, make_chebyshev_grid(96), p);
    const Mode m = dominant_mode(pt.dispersion(), Ks).mode, truth = dominant_mode(ref.dispersion(), Ks).mode;
    ASSERT_EQ(m.symmetry, truth.symmetry) << c.name << " e_w " << c.e_w;
    const MaximumErrors e = maximum_errors(pt.dispersion(), m);
    const double floor = eigenvalue_floor(g);
    const double tK = std::max(std::abs(m.K - truth.K) / truth.K, floor);
    const double tg = std::max(std::abs(m.growth() - truth.growth()), floor * std::abs(truth.omega));
    const double ts = std::max(std::abs(m.speed() - truth.speed()) / std::abs(truth.speed()), floor);
    std::printf("| %s | %.2f | %c%s | K %.7f (%.7f) | %.2g (%.2g) | growth %.9f (%.9f) | %.2g (%.2g) | speed %.7f | %.2g (%.2g) |\n",
                c.name, c.e_w, symmetry_code(m.symmetry), m.confirmed ? "" : " (unconfirmed)", m.K, truth.K, e.K, tK, m.growth(), truth.growth(),
                e.growth_absolute, tg, m.speed(), e.speed, ts);
    for (const auto& [what, est, t] : {std::tuple<const char*, double, double>{"K", e.K, tK}, {"growth", e.growth_absolute, tg},
                                       {"speed", e.speed, ts}}) {
      EXPECT_GE(est, t) << c.name << " e_w " << c.e_w << " " << what;
      // An unconfirmed mode (C's at N = 48; the scenes use 64 there) carries its distance to
      // the other wall row, which can be far above its grid error: bounded, not within 100
      // (C, e_w 0.97: growth estimate 3.6e-2 against a true 2.1e-4, measured).
      if (m.confirmed) EXPECT_LE(est, 100 * t) << c.name << " e_w " << c.e_w << " " << what;
    }
  }
}
