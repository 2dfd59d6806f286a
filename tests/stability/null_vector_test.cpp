// L0's second null vector in the granular channel's symmetric class (issue 9, long-wave onsets;
// docs/validation.md, "The second null vector of L0"): an artefact of the wall-row variant 0,
// absent from variant 1, which has the mass mode alone.
//
// Why: at K = 0 the continuity rows act on v alone (-(nu0 v)' with v0 = 0). Variant 0 keeps
// continuity at both walls, N + 1 rows on the N - 1 free v (v = 0 at the walls), so they obey
// two linear relations: two conserved quantities, two null vectors of L0. The continuous
// problem has one, the mass: d/dY maps v with v(+-1/2) = 0 onto functions of zero mean only.
// In the symmetric class (v odd) both relations fall in the half grid: r = 2 there, 0 in A.
// Variant 1 (v = 0 in the wall's continuity row, y-momentum kept) has N - 1 continuity rows
// on N - 1 unknowns, and in the symmetric class only the mass relation: r = 1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "base_fixture.hpp"
#include "neutral/stability/long_wave.hpp"
#include "neutral/stability/pencil.hpp"
#include "neutral/stability/spectrum.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel gc;

struct Classes {
  Pencil v0, v1;  // the symmetric class pencil of wall-row variants 0 and 1
};

// (nubar, width) = (0.31, 62), e_w = 0.5: figure 6 just after its A -> long-wave switch.
Classes symmetric_pencils(const Grid& g) {
  const BaseSystem sys(gc, g);
  const BaseState st = solve_base_state(sys, granular_params(0.31, 62, 0.5));
  return {restrict_to_class(linearize(sys, st, 0), gc, g.N, Symmetry::Symmetric).pencil,
          restrict_to_class(linearize(sys, st, 1), gc, g.N, Symmetry::Symmetric).pencil};
}
}  // namespace

// Chebyshev N = 48, 64, 96. Variant 1: one null vector, c1 6.9742788 and a2 20.18736 at N = 96
// (N = 128: 6.974278833, 20.1873613); variant 0's mass branch the same to 1.2e-8 (c1) and
// 3e-8 (a2; at N = 64 the variants' a2 are 4e-4 and 6e-4 from N = 96's). Variant 0's other branch
// creeps with N (measured c1 5.630291, 5.633270, 5.638100, 5.640839 at N = 48, 64, 96, 128) and
// has another limit on fd grids (fd order 4, N = 96 and 128: 7.0279, 7.0079, from above,
// while the mass mode's fd c1 is 6.9559, 6.9685 from below): a speed of the grid, not of the
// flow. On fd the two meet, which is what broke the long-wave onsets there.
TEST(NullVector, SecondNullVectorIsTheWallRowVariantsArtefact) {
  const double c1_other[3] = {5.630290808, 5.633269668, 5.638100023};
  const int Ns[3] = {48, 64, 96};
  const double c1_tol[3] = {1e-3, 3e-6, 3e-8}, a2_tol[3] = {5e-2, 4e-4, 1e-7};
  for (int k = 0; k < 3; ++k) {
    const Classes c = symmetric_pencils(make_chebyshev_grid(Ns[k]));
    const auto b0 = long_wave_branches(c.v0, 2), b1 = long_wave_branches(c.v1, 2);
    ASSERT_EQ(b0.size(), 2u) << "N " << Ns[k];
    ASSERT_EQ(b1.size(), 1u) << "N " << Ns[k];
    // The slower branch of variant 0 is the artefact (|w1| sorted).
    EXPECT_NEAR(b0[0].c1, c1_other[k], 1e-8) << "N " << Ns[k];
    // The two variants' mass modes converge together, exponentially: measured |dc1| 4.5e-4,
    // 1.5e-6, 1.2e-8 and |da2| 2.4e-2, 2.0e-4, 3e-8 at N = 48, 64, 96; bounds about twice.
    EXPECT_NEAR(b0[1].c1, b1[0].c1, c1_tol[k]) << "N " << Ns[k];
    EXPECT_NEAR(b0[1].a2, b1[0].a2, a2_tol[k]) << "N " << Ns[k];
    if (Ns[k] == 96) {
      EXPECT_NEAR(b1[0].c1, 6.974278850, 1e-8);
      EXPECT_NEAR(b1[0].a2, 20.18736163, 1e-7);
    }
  }
  const double fd_mass[2] = {6.953880, 6.967623}, fd_other[2] = {7.027850, 7.007857};
  const int fdN[2] = {96, 128};
  for (int k = 0; k < 2; ++k) {
    const Classes c = symmetric_pencils(make_fd_grid(fdN[k], 4));
    const auto b0 = long_wave_branches(c.v0, 2), b1 = long_wave_branches(c.v1, 2);
    ASSERT_EQ(b0.size(), 2u);
    ASSERT_EQ(b1.size(), 1u);
    EXPECT_NEAR(b1[0].c1, fd_mass[k], 1e-5) << "fd N " << fdN[k];
    EXPECT_NEAR(b0[1].c1, fd_other[k], 1e-5) << "fd N " << fdN[k];
  }
}

// The artefact is an eigenvalue of the variant-0 pencil at small K (Omega -> 0 with K, on its
// c1), but not one of variant 1's: no eigenvalue of variant 1 lies near it (Chebyshev N = 64,
// K = 0.005). The mass mode is in both, to 1e-6 relative (the variants differ by N = 64's error, a2 by 2e-4).
TEST(NullVector, ArtefactIsNotInTheOtherVariantsSpectrum) {
  const Classes c = symmetric_pencils(make_chebyshev_grid(64));
  const auto b0 = long_wave_branches(c.v0, 4);
  const double K = 0.005;
  auto nearest = [&](const Pencil& P, cd target) {
    return nearest_eigenpair(generalized_eigen(P.L(K), P.B.cast<cd>(), false, false), target).omega;
  };
  const cd other = long_wave_omega(b0[0], K), mass = long_wave_omega(b0[1], K);
  const cd o0 = nearest(c.v0, other), o1 = nearest(c.v1, other);
  const cd m0 = nearest(c.v0, mass), m1 = nearest(c.v1, mass);
  std::printf("[ null vector ] K %.3g: artefact %.10g%+.10gi (variant 0 %.10g%+.10gi, nearest in variant 1 %.6g%+.6gi); mass %.10g%+.10gi / %.10g%+.10gi\n",
              K, other.real(), other.imag(), o0.real(), o0.imag(), o1.real(), o1.imag(), m0.real(), m0.imag(), m1.real(), m1.imag());
  EXPECT_LT(std::abs(o0 - other), 1e-8 * std::abs(other));
  EXPECT_GT(std::abs(o1 - other), 0.1 * std::abs(other));
  EXPECT_LT(std::abs(m0 - m1), 1e-6 * std::abs(m0));
}
