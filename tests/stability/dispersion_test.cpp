// The spurious-mode judgement (judge_mode, dispersion.hpp): a mode is dropped only when a check
// proves it spurious (no check eigenvalue within kSpuriousDistance = 10% of |Omega|); one the
// checks reproduce only to between the tolerance and 10% is kept as unconfirmed, or, where the
// caller drops unconfirmed modes, reported as unresolved when it grows above every accepted
// mode (issue 10, item 3: no mode lost silently).
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/stability/dispersion.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using nc::testing::granular_params;

namespace {
Mode none() {
  Mode m;
  m.omega = cd(-HUGE_VAL, 0);
  return m;
}
}  // namespace

// worst = 0.05: not reproduced to the tolerance 1e-4, not proved spurious either. Until session
// 12 the unresolved record took only worst <= 1e-2, and such a mode was dropped without a word.
TEST(JudgeMode, AGrowingModeNoCheckProvesSpuriousIsReportedNotDropped) {
  const Grid g = make_chebyshev_grid(32);
  const cd omega(0.3, -2.0);
  Mode m, unresolved = none();
  EXPECT_FALSE(judge_mode(omega, Symmetry::Antisymmetric, 4.5, 0.05, 1e-4, false, g, true, &unresolved, m));
  EXPECT_EQ(unresolved.growth(), 0.3);
  EXPECT_EQ(unresolved.K, 4.5);
  EXPECT_EQ(unresolved.symmetry, Symmetry::Antisymmetric);
  // Kept, flagged, where the caller keeps unconfirmed modes.
  Mode kept, untouched = none();
  EXPECT_TRUE(judge_mode(omega, Symmetry::Symmetric, 4.5, 0.05, 1e-4, true, g, true, &untouched, kept));
  EXPECT_FALSE(kept.confirmed);
  EXPECT_EQ(kept.omega, omega);
  EXPECT_EQ(untouched.growth(), -HUGE_VAL);
}

// Proved spurious (worst 0.5 > kSpuriousDistance), or decaying, or below an accepted mode: no
// record, whatever the caller keeps.
TEST(JudgeMode, ASpuriousOrDecayingModeIsNotReported) {
  const Grid g = make_chebyshev_grid(32);
  Mode m, unresolved = none();
  EXPECT_FALSE(judge_mode(cd(0.3, -2.0), Symmetry::Symmetric, 1.0, 0.5, 1e-4, true, g, true, &unresolved, m));
  EXPECT_FALSE(judge_mode(cd(-0.3, -2.0), Symmetry::Symmetric, 1.0, 0.05, 1e-4, false, g, true, &unresolved, m));
  EXPECT_FALSE(judge_mode(cd(0.3, -2.0), Symmetry::Symmetric, 1.0, 0.05, 1e-4, false, g, false, &unresolved, m));
  EXPECT_EQ(unresolved.growth(), -HUGE_VAL);
  // Confirmed: accepted with its error.
  EXPECT_TRUE(judge_mode(cd(0.3, -2.0), Symmetry::Symmetric, 1.0, 1e-6, 1e-4, false, g, true, &unresolved, m));
  EXPECT_TRUE(m.confirmed);
}

// Point C (nubar 0.15, width 66, e_w 0.5), antisymmetric class, K = 3.2: at N = 48 its least
// stable mode (growth 1.447) is reproduced by the check grid only to between 1e-4 and 10%
// (docs/accuracy.md: C's A mode moves 4e-4 against N = 72), and least_stable, on a relation
// that drops unconfirmed modes, returned the next mode down without a word (ModeFollower's
// Brent test maximised that one at N = 48 until session 12). Now it refuses, naming N; at N =
// 64 the same mode is resolved, and it is the one N = 48 dropped (growth within 1%).
TEST(LeastStable, RefusesWhereTheLeastStableModeIsUnresolved) {
  const granular::GranularChannel problem;
  const auto p = granular_params(0.15, 66.0, 0.5);
  const Symmetry a = Symmetry::Antisymmetric;
  const StabilityPoint coarse(problem, make_chebyshev_grid(48), p);
  try {
    least_stable(coarse.dispersion(), 3.2, &a);
    ADD_FAILURE() << "least_stable returned a mode below the unresolved one";
  } catch (const SolveError& e) {
    EXPECT_NE(std::string(e.what()).find("increase discretization.N"), std::string::npos) << e.what();
  }
  const StabilityPoint fine(problem, make_chebyshev_grid(64), p);
  const Mode m = least_stable(fine.dispersion(), 3.2, &a);
  EXPECT_TRUE(m.confirmed);
  EXPECT_NEAR(m.growth(), 1.447446, 0.01 * 1.447446);
  std::printf("C, A class, K = 3.2: N = 64 growth %.6f (N = 48's unresolved 1.447446)\n", m.growth());
}
