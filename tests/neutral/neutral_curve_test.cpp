// Neutral points by the bordered system and curves traced by LOCA, against the brute-force
// dominant growth rate (full spectra over K, bisection on its sign): the independent check.
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/neutral/brute_force.hpp"
#include "neutral/neutral/neutral_curve.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel problem;

std::vector<double> geometric_K(double a, double b, int n) {
  std::vector<double> k;
  for (int i = 0; i < n; ++i) k.push_back(a * std::pow(b / a, static_cast<double>(i) / (n - 1)));
  return k;
}
}  // namespace

// Newton on (Re g, Im g, Re dOmega/dK) converges quadratically: started from the dominant mode
// at (0.15, 33.3), once the residual is below 1e-3 each step squares it (constant below 1e3),
// down to 1e-10.
TEST(NeutralSystem, BorderedNewtonConvergesQuadratically) {
  const Grid g = make_chebyshev_grid(32);
  const auto p = granular_params(0.15, 33.3, 0.5);
  const StabilityPoint pt(problem, g, p);
  const double K = 0.68;
  const Mode m = least_stable(pt.dispersion(), K);
  const auto raw = pt.dispersion().raw(K, m.symmetry, true);
  const Eigenpair* e = &raw.front();
  for (const auto& r : raw)
    if (std::abs(r.omega - m.omega) < std::abs(e->omega - m.omega)) e = &r;
  NeutralSystem ns(problem, g, p, kWidth, m.symmetry);
  ns.set_borders(e->right, e->left);
  const NeutralPoint np = ns.solve(Eigen::Vector3d(m.omega.imag(), K, 33.3));
  ASSERT_TRUE(np.converged) << np.message;
  const auto& r = np.residuals;
  for (double x : r) std::cout << x << " ";
  std::cout << "\n";
  int checked = 0;
  for (size_t k = 0; k + 1 < r.size(); ++k) {
    if (r[k] > 1e-3 || r[k + 1] < 1e-12) continue;
    EXPECT_LT(r[k + 1], 1e3 * r[k] * r[k]) << r[k] << " -> " << r[k + 1];
    ++checked;
  }
  EXPECT_GE(checked, 1);
  EXPECT_LT(r.back(), 1e-10);
  // The neutral point: the brute-force dominant growth changes sign there.
  auto q = p;
  q[kWidth] = np.mu * (1 - 1e-3);
  EXPECT_LT(dominant_growth(problem, g, q, geometric_K(0.05, 6, 16)).mode.growth(), 0.0);
  q[kWidth] = np.mu * (1 + 1e-3);
  EXPECT_GT(dominant_growth(problem, g, q, geometric_K(0.05, 6, 16)).mode.growth(), 0.0);
}

// The traced boundary (nubar 0.08 -> 0.16, the symmetric finite-K branch) against bisection
// on the brute-force dominant growth rate at three traced nubar: widths agree to 1e-4 relative.
TEST(NeutralCurve, TracedBoundaryMatchesBruteForceBisection) {
  const Grid g = make_chebyshev_grid(32);
  TraceOptions o;
  o.along = kNubar;
  o.mu = kWidth;
  o.from = 0.08;
  o.to = 0.16;
  o.mu_min = 15;
  o.mu_max = 45;
  o.chunk = 0.08;
  o.max_step = 0.02;
  o.K_grid = geometric_K(0.01, 8, 20);
  const NeutralCurve curve = trace_neutral_curve(problem, g, granular_params(0.1, 30, 0.5), o);
  ASSERT_TRUE(curve.complete) << curve.message;
  ASSERT_GE(curve.points.size(), 4u);
  EXPECT_TRUE(curve.switches.empty());
  for (size_t i : {size_t(0), curve.points.size() / 2, curve.points.size() - 1}) {
    const CurvePoint& pt = curve.points[i];
    auto p = granular_params(pt.along, pt.mu, 0.5);
    const double W = critical_by_bisection(problem, g, p, kWidth, pt.mu * 0.98, pt.mu * 1.02, o.K_grid, 2e-5);
    EXPECT_NEAR(pt.mu, W, 1e-4 * W) << "nubar " << pt.along;
    EXPECT_EQ(pt.symmetry, Symmetry::Symmetric);
    EXPECT_FALSE(pt.long_wave);
  }
}
