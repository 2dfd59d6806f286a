// Rayleigh-Benard convection between rigid plates through the same engine path: the critical
// Rayleigh number and wavenumber of the stationary onset, Ra_c = 1707.762, k_c = 3.1163
// (Reid & Harris 1958; Chandrasekhar 1961, table III).
#include <gtest/gtest.h>

#include "neutral/neutral/neutral_system.hpp"
#include "rayleigh_benard/rayleigh_benard.hpp"

using namespace nc;
using namespace nc::rayleigh_benard;

TEST(RayleighBenard, CriticalPointRigidRigid) {
  const RayleighBenard problem;
  double ra[2];
  int k = 0;
  for (int N : {32, 48}) {
    const NeutralPoint np = solve_critical_point(problem, make_chebyshev_grid(N), {1700.0, 1.0}, kRa, 3.1);
    ASSERT_TRUE(np.converged) << np.message;
    EXPECT_EQ(np.symmetry, Symmetry::Symmetric);
    EXPECT_NEAR(np.mu, 1707.762, 0.001);
    EXPECT_NEAR(np.K, 3.1163, 0.0001);
    EXPECT_LT(std::abs(np.omega), 1e-10) << "the onset is stationary";
    ra[k++] = np.mu;
  }
  EXPECT_NEAR(ra[0], ra[1], 1e-9 * ra[1]);
}

// The critical Rayleigh number does not depend on the Prandtl number (stationary onset).
TEST(RayleighBenard, CriticalRaIndependentOfPrandtl) {
  const RayleighBenard problem;
  const NeutralPoint a = solve_critical_point(problem, make_chebyshev_grid(32), {1700.0, 0.1}, kRa, 3.1);
  const NeutralPoint b = solve_critical_point(problem, make_chebyshev_grid(32), {1700.0, 10.0}, kRa, 3.1);
  ASSERT_TRUE(a.converged && b.converged);
  EXPECT_NEAR(a.mu, b.mu, 1e-8 * a.mu);
}
