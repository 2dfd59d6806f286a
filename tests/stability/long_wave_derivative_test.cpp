// The exact derivative of the long-wave expansion (LongWaveSeries::derivative) and of the class
// pencil along a base tangent (PencilCache::class_pencil_derivatives): against the closed form
// of Taylor dispersion, and on the granular channel against Richardson-extrapolated central
// differences of a2 on pencils moved along the tangent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "base_fixture.hpp"
#include "neutral/stability/long_wave.hpp"
#include "neutral/stability/pencil_cache.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel gc;

// u_tau + a Y^2 u_X = D u_XX + u_YY, u_Y = 0 at the walls (long_wave_test.cpp's Taylor
// dispersion problem), and its derivatives in a and in D: L1 = -i a diag(Y^2) and
// L2 = -D I on interior rows, so dL1/da = -i diag(Y^2), dL2/dD = -I there, nothing else moves.
struct Taylor {
  Pencil P, dP_da, dP_dD;
};
Taylor taylor(int N, double a, double D) {
  const Grid g = make_chebyshev_grid(N);
  const int n = N + 1;
  Taylor t;
  Pencil& P = t.P;
  P.L0 = g.D2.cast<cd>();
  P.L1 = Eigen::MatrixXcd::Zero(n, n);
  P.L2 = Eigen::MatrixXcd::Zero(n, n);
  P.B = Eigen::MatrixXd::Identity(n, n);
  for (int i : {0, N}) {
    P.L0.row(i) = g.D1.row(i).cast<cd>();
    P.B(i, i) = 0;
  }
  t.dP_da = t.dP_dD = P;
  for (Pencil* d : {&t.dP_da, &t.dP_dD}) {
    d->L0.setZero();
    d->L1.setZero();
    d->L2.setZero();
    d->B.setZero();
  }
  for (int i = 1; i < N; ++i) {
    const double y2 = g.y(i) * g.y(i);
    P.L1(i, i) = cd(0, -a * y2);
    P.L2(i, i) = -D;
    t.dP_da.L1(i, i) = cd(0, -y2);
    t.dP_dD.L2(i, i) = -1;
  }
  return t;
}
}  // namespace

// w1 = -i a/12 and a2 = -D - a^2/7560 (long_wave_test.cpp derives both): dw1/da = -i/12,
// da2/da = -2a/7560, da2/dD = -1, dw1/dD = 0. The polynomial qk are exact on the grid, so the
// derivatives are exact to round-off: 1e-12 relative.
TEST(LongWaveDerivative, TaylorDispersionClosedForm) {
  const double a = 24, D = 0.5;
  const Taylor t = taylor(32, a, D);
  const LongWaveSeries s(t.P, 4);
  const std::vector<cd> da = s.derivative(t.dP_da), dD = s.derivative(t.dP_dD);
  ASSERT_EQ(da.size(), 5u);
  EXPECT_LT(std::abs(da[1] - cd(0, -1.0 / 12)), 1e-12);
  EXPECT_NEAR(da[2].real(), -2 * a / 7560, 1e-12);
  EXPECT_LT(std::abs(dD[1]), 1e-12);
  EXPECT_NEAR(dD[2].real(), -1.0, 1e-12);
  // a4 has no closed form here: its derivative against a Richardson difference in a (steps
  // 1e-2 and 5e-3; the remainder O(h^4) ~ 1e-10 of a4's size).
  auto a4_at = [&](double av) { return long_wave_expansion(taylor(32, av, D).P, 4).a4; };
  const double h = 1e-2;
  const double d1 = (a4_at(a + h) - a4_at(a - h)) / (2 * h), d2 = (a4_at(a + h / 2) - a4_at(a - h / 2)) / h;
  const double fd = (4 * d2 - d1) / 3;
  std::printf("[ long-wave ] Taylor: da4/da exact %.12g, differences %.12g\n", da[4].real(), fd);
  EXPECT_NEAR(da[4].real(), fd, 1e-8 * std::abs(fd));
}

namespace {
// da2/dp_k at a granular point, exact (class_pencil_derivatives, LongWaveSeries) and by
// Richardson on central differences of a2 on the moved pencils (steps h, h/2). Returns the
// relative difference, the larger of the two for the Richardson pair's own spread.
struct A2Check {
  double exact, fd, spread;
};
A2Check check_a2_derivative(PencilCache& cache, const std::vector<double>& p, int k, double h) {
  const Pencil& P = cache.class_pencil(p, Symmetry::Symmetric).pencil;
  const auto branches = long_wave_branches(P, 2);
  const LongWaveExpansion* best = &branches[0];
  for (const auto& b : branches)
    if (std::abs(b.a2) < std::abs(best->a2)) best = &b;
  const Eigen::VectorXcd q0 = best->q[0];
  const LongWaveSeries s(P, 2, &q0, best->null_dimension);
  const Pencil dP = cache.class_pencil_derivatives(p, Symmetry::Symmetric, {k}).at(0);
  const double exact = s.derivative(dP)[2].real();
  auto a2_at = [&](double hh) {
    return long_wave_expansion(cache.moved_class_pencil(p, Symmetry::Symmetric, k, hh).pencil, 2, &q0, best->null_dimension).a2;
  };
  const double d1 = (a2_at(h) - a2_at(-h)) / (2 * h), d2 = (a2_at(h / 2) - a2_at(-h / 2)) / h;
  const double fd = (4 * d2 - d1) / 3;
  return {exact, fd, std::abs(d2 - fd)};
}
}  // namespace

// Two granular points on figure 6's long-wave branch (e_w = 0.5, N = 40): point B's nubar at
// its a2 = 0 width (0.40, 18.4524) and the steep stretch after the A -> long-wave switch
// (0.31, 40.65). In the width and in e_p, with differences at h = 1e-3 relative: Richardson's
// remainder is O(h^4); the tolerance is 1e-6 relative of the derivative.
TEST(LongWaveDerivative, GranularA2AgainstRichardson) {
  const Grid g = make_chebyshev_grid(40);
  for (const auto& [nubar, width] : {std::pair{0.40, 18.4524}, std::pair{0.31, 40.65}}) {
    PencilCache cache(gc, g);
    const auto p = granular_params(nubar, width, 0.5);
    for (int k : {kWidth, kEp, kNubar}) {
      const double h = 1e-3 * std::max(1.0, std::abs(p[k]));
      const A2Check c = check_a2_derivative(cache, p, k, h);
      std::printf("[ long-wave ] (%.2f, %.4f) da2/dp%d: exact %.12g, Richardson %.12g (spread %.2e)\n", nubar, width, k,
                  c.exact, c.fd, c.spread);
      EXPECT_NEAR(c.exact, c.fd, 1e-6 * std::abs(c.fd)) << "nubar " << nubar << ", parameter " << k;
    }
  }
}

// The derivative pencils themselves: class_pencil_derivatives against central differences of
// the moved pencils (h = 1e-4 relative, O(h^2) = 1e-8 of the pencil's curvature), entry by
// entry relative to the largest entry of each matrix.
TEST(LongWaveDerivative, PencilDerivativeAgainstMovedPencils) {
  const Grid g = make_chebyshev_grid(24);
  PencilCache cache(gc, g);
  const auto p = granular_params(0.3, 40, 0.5);
  const std::vector<int> ks = {kWidth, kEp, kEw, kNubar};
  const std::vector<Pencil> d = cache.class_pencil_derivatives(p, Symmetry::Antisymmetric, ks);
  for (size_t j = 0; j < ks.size(); ++j) {
    const double h = 1e-4 * std::max(1.0, std::abs(p[ks[j]]));
    const Pencil plus = cache.moved_class_pencil(p, Symmetry::Antisymmetric, ks[j], h).pencil;
    const Pencil minus = cache.moved_class_pencil(p, Symmetry::Antisymmetric, ks[j], -h).pencil;
    auto rel = [&](const auto& exact, const auto& a, const auto& b) {
      const double scale = exact.cwiseAbs().maxCoeff();
      return ((a - b) / (2 * h) - exact).cwiseAbs().maxCoeff() / scale;
    };
    EXPECT_LT(rel(d[j].L0, plus.L0, minus.L0), 1e-7) << ks[j];
    EXPECT_LT(rel(d[j].L1, plus.L1, minus.L1), 1e-7) << ks[j];
    EXPECT_LT(rel(d[j].L2, plus.L2, minus.L2), 1e-7) << ks[j];
    EXPECT_LT(rel(d[j].B, plus.B, minus.B), 1e-7) << ks[j];
  }
}
