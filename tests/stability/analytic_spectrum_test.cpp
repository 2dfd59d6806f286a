// An operator with a known spectrum through the same path as granular flow (PdeProblem ->
// BaseSystem -> linearize -> symmetry classes -> QZ -> spurious-mode filter):
// advection-diffusion  u_tau = -c u_X + u_XX + u_YY,  u = 0 at Y = -+1/2.
// Modes cos(m pi Y) (m odd, symmetric) and sin(m pi Y) (m even, antisymmetric):
//   Omega = -(m pi)^2 - K^2 - i c K.
#include <gtest/gtest.h>

#include <cmath>

#include "neutral/neutral/growth_map.hpp"
#include "neutral/stability/dispersion.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;

namespace {
class AdvectionDiffusion : public ProblemModel<AdvectionDiffusion> {
 public:
  std::string name() const override { return "advection_diffusion"; }
  std::string citation() const override { return "textbook"; }
  std::vector<FieldInfo> fields() const override { return {{"u", Parity::Even}}; }
  std::vector<ParamInfo> parameters() const override { return {{"c", ParamRole::State, 2.5, {-1e9, 1e9, true, true}, "speed"}}; }
  std::vector<int> wall_rows() const override { return {0}; }
  std::vector<std::string> base_fields() const override { return {"u"}; }
  std::vector<int> base_rows() const override { return {0}; }
  std::vector<BaseConstraint> base_constraints() const override { return {}; }
  void base_guess(double*, double, double* b) const override { b[0] = 0.1; }
  std::vector<std::pair<std::string, double>> base_summary(const double*, const std::vector<std::vector<double>>&,
                                                           const std::vector<double>&) const override { return {}; }
  template <class S> void interior_t(const S* p, const Jet<S>* q, const S* qt, S* r) const {
    r[0] = -qt[0] + (-p[0] * dX(q[0]) + dX(dX(q[0])) + dY(dY(q[0]))).v;
  }
  template <class S> void wall_t(int, const S*, const Jet<S>* q, S* r) const { r[0] = q[0].v; }
  template <class S> void base_to_full_t(const S*, const Jet<S>* b, Jet<S>* q) const { q[0] = b[0]; }
  template <class S> S constraint_integrand_t(int, const S*, const Jet<S>*) const { return S(0); }
};
}  // namespace

TEST(AnalyticSpectrum, AdvectionDiffusionEigenvaluesToRoundOff) {
  AdvectionDiffusion problem;
  const StabilityPoint point(problem, make_chebyshev_grid(32), {2.5});
  const double K = 1.7;
  for (Symmetry s : {Symmetry::Symmetric, Symmetry::Antisymmetric}) {
    const auto modes = point.dispersion().modes(K, s, 4);
    ASSERT_EQ(modes.size(), 4u);
    for (int j = 0; j < 4; ++j) {
      const int m = s == Symmetry::Symmetric ? 2 * j + 1 : 2 * j + 2;
      const cd exact(-(m * M_PI) * (m * M_PI) - K * K, -2.5 * K);
      EXPECT_LT(std::abs(modes[j].omega - exact), 1e-9 * std::abs(exact)) << "m = " << m;
    }
  }
}

// The growth map (growth_map.hpp) called without a scene, on a (K, c) grid: each point the least
// stable mode at its K, Omega = -pi^2 - K^2 - i c K (m = 1, class S), in rows of c.
TEST(AnalyticSpectrum, GrowthMapOnAWavenumberAxis) {
  AdvectionDiffusion problem;
  MapAxis K, c;
  K.column = "K", K.lo = 0.5, K.hi = 1.5, K.n = 3;
  c.column = "c", c.param = 0, c.lo = -1, c.hi = 2, c.n = 2;
  CaseOptions serial;
  serial.threads = 1;
  const std::vector<MapCell> cells = growth_map(problem, make_chebyshev_grid(24), {2.5}, K, c, {}, serial);
  ASSERT_EQ(cells.size(), 6u);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) {
      const MapCell& m = cells[j * 3 + i];
      EXPECT_EQ(m.x, K.value(i));
      EXPECT_EQ(m.y, c.value(j));
      EXPECT_NEAR(m.growth, -M_PI * M_PI - m.x * m.x, 1e-9 * M_PI * M_PI);
      EXPECT_EQ(m.symmetry, 'S');
    }
}
