// A mode followed by Newton on the bordered system (no spectrum) against dense QZ spectra.
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/stability/mode_follower.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel problem;

FollowedMode from_dense(const DispersionRelation& d, double K, Symmetry s) {
  const Mode top = d.modes(K, s, 1)[0];
  const auto raw = d.raw(K, s, true);
  const Eigenpair& e = nearest_eigenpair(raw, top.omega);
  FollowedMode m;
  m.symmetry = s;
  m.K = K;
  m.omega = e.omega;
  m.right = e.right;
  m.left = e.left;
  return m;
}
}  // namespace

// Omega_KK from one back-substitution against a central difference of QZ eigenvalues in K
// (point A, both classes, N = 32): 1e-5 relative.
TEST(ModeFollower, SecondDerivativeInKMatchesQZ) {
  const StabilityPoint pt(problem, make_chebyshev_grid(32), granular_params(0.15, 33.3, 0.5));
  const DispersionRelation& d = pt.dispersion();
  for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    const double K = 1.3, h = 1e-3;
    FollowedMode m = from_dense(d, K, s);
    ASSERT_TRUE(follow_at_K(d.pencil(s).pencil, m).converged);
    const Eigen::VectorXcd c = m.right / m.right.squaredNorm(), b = m.left / m.left.norm();
    const BorderedSolve bs = bordered_solve(d.pencil(s).pencil, m.omega, K, b, c);
    EXPECT_LT(std::abs(bs.g), 1e-10);
    const cd wKK = second_K_derivative(d.pencil(s).pencil, bs, K);
    auto at = [&](double k) { return nearest_eigenpair(d.raw(k, s), m.omega).omega; };
    const cd fd = (at(K + h) - 2.0 * at(K) + at(K - h)) / (h * h);
    EXPECT_LT(std::abs(wKK - fd), 1e-5 * std::abs(fd)) << symmetry_code(s) << " " << wKK << " vs " << fd;
  }
}

// The largest growth over K of the dominant symmetric mode at point A (0.15, 33.3; paper: K
// about 0.68) and of the antisymmetric mode at point C (0.15, 66; K about 4.0), each from a
// start 30% off in K, against Brent's maximisation on QZ spectra with the spurious-mode
// check: K to 1e-5, growth to 1e-9, in at most 20 LU factorisations. The eigenvalue itself is
// compared with QZ's at the followed K, to 1e-9: at Brent's K it differs by dOmega/dK (the
// speed, about 5) times the maximisers' distance, which round-off alone moves by 1e-6 where the
// growth is this flat (the closures by series in nu moved it so: omega 4.5e-6 apart).
// N = 64: at N = 48 point C's antisymmetric mode (growth 1.82 at K = 3.97) is not resolved to
// the check's 1e-4 (docs/accuracy.md), so Brent on the resolved modes maximised the next mode
// down without a word; since session 12 the spectra refuse (issue 10: no mode lost silently).
TEST(ModeFollower, MaximumOverKMatchesBrentOnSpectra) {
  struct Case { double width, K_start; Symmetry s; double a, b, c; };
  for (const Case& cs : {Case{33.3, 0.9, Symmetry::Symmetric, 0.4, 0.68, 1.0},
                         Case{66.0, 3.0, Symmetry::Antisymmetric, 3.2, 4.0, 4.8}}) {
    const StabilityPoint pt(problem, make_chebyshev_grid(64), granular_params(0.15, cs.width, 0.5));
    const DispersionRelation& d = pt.dispersion();
    const Maximum brent = maximise_growth(d, cs.s, cs.a, cs.b, cs.c, 1e-8);
    FollowedMode m = from_dense(d, cs.K_start, cs.s);
    const FollowResult r = follow_to_maximum(d.pencil(cs.s).pencil, m);
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_NEAR(m.K, brent.mode.K, 1e-5);
    EXPECT_NEAR(m.growth(), brent.mode.growth(), 1e-9);
    const cd qz = nearest_eigenpair(d.raw(m.K, cs.s), m.omega).omega;
    EXPECT_LT(std::abs(m.omega - qz), 1e-9 * std::abs(m.omega)) << m.omega << " vs QZ " << qz;
    EXPECT_LE(r.solves, 20) << symmetry_code(cs.s);  // measured: 15 from 25% off (steps held to 25% of K)
  }
}

// Warm start across parameters: the maximum at width 33.3 followed to the base state at
// width 36 (8% away) lands on the same maximum as a dense scan there.
TEST(ModeFollower, WarmStartAcrossParameters) {
  const Grid g = make_chebyshev_grid(32);
  const StabilityPoint p1(problem, g, granular_params(0.15, 33.3, 0.5)), p2(problem, g, granular_params(0.15, 36.0, 0.5));
  FollowedMode m = from_dense(p1.dispersion(), 0.68, Symmetry::Symmetric);
  ASSERT_TRUE(follow_to_maximum(p1.dispersion().pencil(Symmetry::Symmetric).pencil, m).converged);
  ASSERT_TRUE(follow_to_maximum(p2.dispersion().pencil(Symmetry::Symmetric).pencil, m).converged);
  const Maximum brent = maximise_growth(p2.dispersion(), Symmetry::Symmetric, 0.4, 0.68, 1.0, 1e-8);
  EXPECT_NEAR(m.K, brent.mode.K, 1e-5);
  EXPECT_NEAR(m.growth(), brent.mode.growth(), 1e-9);
}
