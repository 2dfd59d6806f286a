// The dispersion scan as an engine call (dispersion_scan.hpp), without the scene.
#include <gtest/gtest.h>

#include <cmath>

#include "neutral/stability/dispersion_scan.hpp"
#include "rayleigh_benard/rayleigh_benard.hpp"

using namespace nc;

// Rayleigh-Benard at Ra = 1707.762, k from 3.0 to 3.2 (5 samples, 2 modes each, N = 32): a
// sample per k and class (S before A), and the dominant mode refined between the samples is
// the stationary onset at k_c = 3.1163 (Reid & Harris 1958), neutral to 1e-5 and in class S,
// with error estimates below 1e-4.
TEST(DispersionScan, RayleighBenardOnsetIsTheDominantMode) {
  const rayleigh_benard::RayleighBenard problem;
  const StabilityPoint point(problem, make_chebyshev_grid(32), {1707.762, 1.0}, true);
  const DispersionScan scan = scan_dispersion(problem, point.dispersion(), 3.0, 3.2, 5, 2);
  ASSERT_EQ(scan.samples.size(), 10u);
  EXPECT_DOUBLE_EQ(scan.samples[4].K, 3.1);
  EXPECT_EQ(scan.samples[4].symmetry, Symmetry::Symmetric);
  EXPECT_EQ(scan.samples[5].symmetry, Symmetry::Antisymmetric);
  for (const ScanSample& s : scan.samples) EXPECT_EQ(s.modes.size(), 2u) << s.K;
  EXPECT_NEAR(scan.dominant.mode.K, 3.1163, 1e-3);
  EXPECT_LT(std::abs(scan.dominant.mode.growth()), 1e-5);
  EXPECT_LT(std::abs(scan.dominant.mode.frequency()), 1e-9);
  EXPECT_EQ(scan.dominant.mode.symmetry, Symmetry::Symmetric);
  EXPECT_LT(scan.errors.K, 1e-4);
}
