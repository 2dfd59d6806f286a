// The exact derivative of the long-wave expansion (LongWaveSeries::derivative) and of the class
// pencil along a base tangent (PencilCache::class_pencil_derivatives) on the granular channel,
// against Richardson-extrapolated central differences of a2 on pencils moved along the
// tangent, and of the pencils themselves (the closed form of Taylor dispersion:
// long_wave_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "base_fixture.hpp"
#include "neutral/stability/long_wave.hpp"
#include "neutral/stability/pencil_cache.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel gc;

// da2/dp_k at a granular point, exact (class_pencil_derivatives, LongWaveSeries) and by
// Richardson on central differences of a2 on the moved pencils (steps h, h/2), with the
// Richardson value's distance from the plain central difference at h/2 (its own spread).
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
