// The most stable point of a boundary continued in a third parameter (most_stable.hpp), as an
// engine call without the sensitivity scene, on a problem whose boundary has a maximum in
// closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "neutral/neutral/most_stable.hpp"
#include "scene/swift_hohenberg_base.hpp"

using namespace nc;

namespace {

// The Swift-Hohenberg operator of tests/scene with a term s D^2 u:
//   u_tau = r u - (4 + d_XX)^2 u + D u_YY + s D^2 u,   u = 0 at Y = -+1/2,
// so Omega = r - (4 - K^2)^2 - D (n pi)^2 + s D^2: the least stable mode is n = 1 at K = 2 and
// the boundary in (D, r) the parabola r = pi^2 D - s D^2, whose maximum (the most stable
// point) is D* = pi^2 / (2 s), r* = pi^4 / (4 s).
class ConcaveBoundary : public nc::testing::SwiftHohenbergBase<ConcaveBoundary> {
 public:
  enum Param { kR = 0, kD, kS };
  std::string name() const override { return "concave_boundary"; }
  std::string citation() const override { return "tests/neutral/most_stable_test.cpp (a known spectrum)"; }
  std::vector<ParamInfo> parameters() const override {
    return {{"r", ParamRole::State, 5.0, {0.0, 1e6, false, true}, "growth of the linear term"},
            {"D", ParamRole::Material, 1.0, {0.0, 100.0, false, true}, "diffusivity across the channel"},
            {"s", ParamRole::Material, 1.0, {0.0, 100.0, false, true}, "growth proportional to D^2"}};
  }
  std::vector<std::pair<std::string, double>> base_summary(const double*, const std::vector<std::vector<double>>&,
                                                           const std::vector<double>&) const override {
    return {};
  }
  template <class S>
  void interior_t(const S* p, const Jet<S>* q, const S* q_t, S* r) const {
    const Jet<S>&u = q[0], &w = q[1];
    r[0] = (p[kR] * u - (dX(dX(w)) + 4.0 * w) + p[kD] * dY(dY(u)) + p[kS] * p[kD] * p[kD] * u).v - q_t[0];
    r[1] = w_row(q);
  }
};

TraceOptions plane_D_r() {
  TraceOptions o;
  o.along = "D";
  o.solve_for = "r";
  o.mu_min = 2;
  o.mu_max = 40;
  for (int k = 0; k < 12; ++k) o.K_grid.push_back(0.5 * std::pow(8.0, k / 11.0));
  return o;
}

}  // namespace

// s = 1 and 1.125 from D = 4.8 in windows of -+0.3: D* = 4.934802201 and 4.386490845, the
// second found after the window moves down once (from [4.635, 5.235], where the maximum is the
// edge 4.635), each a smooth maximum refined by the parabola through three rows. The rows are
// solved to about 1e-10 (N = 16 holds pi^2 to about 1e-10): measured D* off by 2e-9 and 5e-9,
// r* to 10 digits. (The tracer stops at this boundary's maximum with other windows, "the
// traced branch turns back in D", or runs out of LOCA steps near it: s = 1.5 and 2 from
// windows of -+0.5, s = 1.1 from -+0.3; then the step is `stopped` or an edge.)
TEST(MostStable, ContinuedInAThirdParameterFollowsTheClosedForm) {
  const ConcaveBoundary problem;
  const std::vector<MostStableStep> steps = continue_most_stable(problem, make_chebyshev_grid(16), {5.0, 1.0, 1.0},
                                                                 ConcaveBoundary::kS, 1, 1.125, 2, 4.8, 0.3, plane_D_r());
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].value, 1);
  EXPECT_EQ(steps[1].value, 1.125);
  for (const MostStableStep& st : steps) {
    const double s = st.value;
    ASSERT_EQ(st.status, "found") << s << " " << st.stopped;
    EXPECT_EQ(st.stopped, "") << s;
    EXPECT_EQ(st.point.kind, "smooth") << s;
    EXPECT_NEAR(st.point.along, M_PI * M_PI / (2 * s), 1e-7) << s;
    EXPECT_NEAR(st.point.mu, std::pow(M_PI, 4) / (4 * s), 1e-8) << s;
    EXPECT_NEAR(st.point.K, 2, 1e-6) << s;
    EXPECT_LT(st.error, 1e-8) << s;  // measured 1.8e-10 and 1.7e-10
  }
}

// s = 0.5 near D = 10: the boundary (r* = 48.7) lies above mu_max = 40 throughout the window
// [9.5, 10.5], so the step is stable, with the largest dominant growth at r = 40 over the
// window's ends and middle 40 - r_c(10.5) = 40 - (10.5 pi^2 - 0.5 10.5^2) = -8.506.
TEST(MostStable, NoBoundaryBelowMuMaxIsStableWithItsGrowth) {
  const ConcaveBoundary problem;
  const std::vector<MostStableStep> steps = continue_most_stable(problem, make_chebyshev_grid(16), {5.0, 1.0, 1.0},
                                                                 ConcaveBoundary::kS, 0.5, 0.5, 3, 10, 0.5, plane_D_r());
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].status, "stable");
  EXPECT_FALSE(steps[0].point.found);
  EXPECT_NEAR(steps[0].growth_at_mu_max, 40 - (10.5 * M_PI * M_PI - 0.5 * 10.5 * 10.5), 1e-4);
}
