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
// (0.31, 40.65). In the width, e_p and nubar, against Richardson with steps h and h/2. At
// (0.40, 18.45), h = 1e-3 relative: agreement to 1.4e-9. At (0.31, 40.65) a2 is far from
// linear over 1e-3 in e_p or nubar (Richardson's pair differ by 1.2 in da2/de_p = -200 and by
// 71 in da2/dnubar = 773 at h = 1e-3): there the differences converge only at smaller steps,
// and the test asks the sequence h = 1e-4, 1e-5 to approach the exact value.
TEST(LongWaveDerivative, GranularA2AgainstRichardson) {
  const Grid g = make_chebyshev_grid(40);
  for (const auto& [nubar, width] : {std::pair{0.40, 18.4524}, std::pair{0.31, 40.65}}) {
    PencilCache cache(gc, g);
    const auto p = granular_params(nubar, width, 0.5);
    for (int k : {kWidth, kEp, kNubar}) {
      double previous = HUGE_VAL;
      for (double rh : {1e-3, 1e-4, 1e-5}) {
        const double h = rh * std::max(1.0, std::abs(p[k]));
        const A2Check c = check_a2_derivative(cache, p, k, h);
        const double err = std::abs(c.exact - c.fd) / std::abs(c.exact);
        std::printf("[ long-wave ] (%.2f, %.4f) da2/dp%d, h %.0e: exact %.12g, Richardson %.12g (spread %.2e, off %.2e)\n",
                    nubar, width, k, rh, c.exact, c.fd, c.spread, err);
        if (nubar > 0.35 && rh == 1e-3) EXPECT_LT(err, 1e-8) << "nubar " << nubar << ", parameter " << k;
        if (nubar < 0.35 && rh < 1e-3) EXPECT_LT(err, std::max(1e-6, 0.1 * previous)) << "nubar " << nubar << ", parameter " << k;
        previous = err;
      }
    }
  }
}

// The derivative pencils themselves: class_pencil_derivatives against Richardson on central
// differences of the moved pencils, entry by entry relative to the largest entry of each
// matrix, to 1e-9. At h = 1e-3 relative the differences' remainder (O(h^4)) was 1.3e-8 (L2 in
// e_p); h = 2.5e-4 divides it by 256 while round-off (1e-16 / h) stays below 1e-12.
TEST(LongWaveDerivative, PencilDerivativeAgainstMovedPencils) {
  const Grid g = make_chebyshev_grid(24);
  PencilCache cache(gc, g);
  const auto p = granular_params(0.3, 40, 0.5);
  const std::vector<int> ks = {kWidth, kEp, kEw, kNubar};
  const std::vector<Pencil> d = cache.class_pencil_derivatives(p, Symmetry::Antisymmetric, ks);
  for (size_t j = 0; j < ks.size(); ++j) {
    const double h = 2.5e-4 * std::max(1.0, std::abs(p[ks[j]]));
    auto moved = [&](double hh) { return cache.moved_class_pencil(p, Symmetry::Antisymmetric, ks[j], hh).pencil; };
    const Pencil plus = moved(h), minus = moved(-h), plus2 = moved(h / 2), minus2 = moved(-h / 2);
    // Richardson on central differences (steps h, h/2), relative to the largest entry.
    auto rel = [&](const auto& exact, const auto& a, const auto& b, const auto& a2, const auto& b2) {
      const auto fd = (4.0 * (a2 - b2) / h - (a - b) / (2 * h)) / 3.0;
      return (fd - exact).cwiseAbs().maxCoeff() / exact.cwiseAbs().maxCoeff();
    };
    EXPECT_LT(rel(d[j].L0, plus.L0, minus.L0, plus2.L0, minus2.L0), 1e-9) << ks[j];
    EXPECT_LT(rel(d[j].L1, plus.L1, minus.L1, plus2.L1, minus2.L1), 1e-9) << ks[j];
    EXPECT_LT(rel(d[j].L2, plus.L2, minus.L2, plus2.L2, minus2.L2), 1e-9) << ks[j];
    EXPECT_LT(rel(d[j].B, plus.B, minus.B, plus2.B, minus2.B), 1e-9) << ks[j];
  }
}
