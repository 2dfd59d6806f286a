// Plane Poiseuille flow through the granular engine's path (residual -> AD -> symmetry class ->
// QZ -> bordered neutral system): the published Orr-Sommerfeld numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "neutral/neutral/neutral_system.hpp"
#include "plane_poiseuille/plane_poiseuille.hpp"

using namespace nc;
using namespace nc::poiseuille;

// Orszag (1971), table 2: at Re = 10000, alpha = 1 the least stable eigenvalue is
// c = 0.23752649 + 0.00373967 i. Omega = -i alpha c, so Re Omega = alpha c_i.
TEST(OrrSommerfeld, OrszagEigenvalueAtRe10000) {
  const PlanePoiseuille problem;
  const StabilityPoint pt(problem, make_chebyshev_grid(64), {10000.0});
  const Mode m = least_stable(pt.dispersion(), 1.0);
  EXPECT_EQ(m.symmetry, Symmetry::Symmetric);
  EXPECT_NEAR(m.speed(), 0.23752649, 1e-8);
  EXPECT_NEAR(m.growth(), 0.00373967, 1e-8);
}

// The critical point by the bordered system (omega, alpha, Re): Orszag (1971) gives
// Re_c = 5772.22, alpha_c = 1.02056, c = 0.264 (to his digits); N = 64 and 80 agree to 1e-9.
TEST(OrrSommerfeld, CriticalPointByTheBorderedSystem) {
  const PlanePoiseuille problem;
  double re[2];
  int k = 0;
  for (int N : {64, 80}) {
    const NeutralPoint np = solve_critical_point(problem, make_chebyshev_grid(N), {5800.0}, kRe, 1.02);
    ASSERT_TRUE(np.converged) << np.message;
    EXPECT_NEAR(np.mu, 5772.22, 0.005);
    EXPECT_NEAR(np.K, 1.02056, 0.00005);
    EXPECT_NEAR(np.speed(), 0.264, 0.0005);
    re[k++] = np.mu;
  }
  EXPECT_NEAR(re[0], re[1], 1e-9 * re[1]);
}
