// Issue 10, item 5: the error estimates are honest. At the paper's points A (0.15, 33.3),
// B (0.40, 33.3) and C (0.15, 66), both walls (e_w = 0.5, 0.97), the estimate of each base-state
// summary value (summary_errors: re-converged on 1.5 N) bounds its true error (against
// Chebyshev N = 160) and is within a factor 100 of it; the true error is taken no smaller than
// the round-off floor base_state_floor(N) the estimate is held to. The measured table is in
// docs/accuracy.md ("Error estimates against true errors"); printed here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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
    const BaseSystem s(problem, g), check(problem, check_grid(g)), ref(problem, make_chebyshev_grid(c.N == 48 ? 160 : 256));
    const BaseState st = solve_base_state(s, p), truth = solve_base_state(ref, p);
    const auto est = summary_errors(s, st, check);
    const auto a = summarize(s, st), b = summarize(ref, truth);
    double worst_ratio = 0, best_ratio = HUGE_VAL, worst_est = 0, worst_true = 0;
    for (size_t k = 0; k < a.size(); ++k) {
      const double t = std::max(std::abs(a[k].second - b[k].second) / std::abs(b[k].second), base_state_floor(g));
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
