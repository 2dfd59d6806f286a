// How far the most stable point and the switches of a boundary move per change of a parameter
// (src/scene/boundary_movement.hpp), on curves whose movement is known in closed form.
#include <gtest/gtest.h>

#include "scene/boundary_movement.hpp"

using namespace nc;

namespace {

// A row at `along` of branch b with mu and its gradient {dmu/dalong, dmu/dp}.
void add_row(NeutralCurve& c, std::vector<BoundaryGradient>& g, int b, double along, double mu, double mu_a, double mu_p) {
  CurvePoint r;
  r.along = along, r.mu = mu, r.branch = b, r.K = 1;
  c.points.push_back(r);
  BoundaryGradient d;
  d.dmu_dp = {mu_a, mu_p};
  d.converged = true;
  g.push_back(d);
}

}  // namespace

// mu(a, p) = 60 - 100 (a - 0.3 - 0.02 p)^2 + 5 p: at p = 0 the maximum is at a* = 0.3, mu* = 60,
// and it moves by d a*/dp = 0.02, d mu*/dp = 5 (envelope). The parabolas through three unequally
// spaced rows are exact for it.
TEST(BoundaryMovement, SmoothMaximumMovesByTheEnvelopeAndTheCurvature) {
  NeutralCurve c;
  std::vector<BoundaryGradient> g;
  for (double a : {0.27, 0.285, 0.295, 0.31, 0.33})
    add_row(c, g, 0, a, 60 - 100 * (a - 0.3) * (a - 0.3), -200 * (a - 0.3), 4 * (a - 0.3) + 5);
  const std::vector<PointMovement> m = boundary_movement(c, g);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].point, "most_stable");
  EXPECT_EQ(m[0].kind, "smooth");
  ASSERT_TRUE(m[0].has_gradient);
  EXPECT_NEAR(m[0].along, 0.3, 1e-12);
  EXPECT_NEAR(m[0].mu, 60, 1e-10);
  EXPECT_NEAR(m[0].dalong_dp[0], 0.02, 1e-10);
  EXPECT_NEAR(m[0].dmu_dp[0], 5, 1e-10);
  EXPECT_EQ(movement_rows(c), (std::vector<int>{1, 2, 3}));
}

// Two branches m1 = 50 + 10 a + 3 p (rows up to the switch) and m2 = 80 - 20 a + p cross at
// a* = 1 - p / 15, mu* = 60 + 7 p / 3: the most stable point is the switch, moving by
// d a*/dp = -1/15 and d mu*/dp = 7/3; a maximum at the first row of a falling curve stays there.
TEST(BoundaryMovement, SwitchMovesAsTheCrossingOfItsBranches) {
  NeutralCurve c;
  std::vector<BoundaryGradient> g;
  for (double a : {0.8, 0.9, 1.0}) add_row(c, g, 0, a, 50 + 10 * a, 10, 3);
  for (double a : {1.0, 1.1}) add_row(c, g, 1, a, 80 - 20 * a, -20, 1);
  BranchSwitch s;
  s.along = 1.0, s.mu = 60, s.from_branch = 0, s.to_branch = 1;
  c.switches.push_back(s);
  const std::vector<PointMovement> m = boundary_movement(c, g);
  ASSERT_EQ(m.size(), 2u);
  for (const auto& pm : m) {
    SCOPED_TRACE(pm.point);
    EXPECT_EQ(pm.kind, "switch");
    ASSERT_TRUE(pm.has_gradient);
    EXPECT_NEAR(pm.dalong_dp[0], -1.0 / 15, 1e-14);
    EXPECT_NEAR(pm.dmu_dp[0], 7.0 / 3, 1e-13);
  }
  EXPECT_EQ(m[1].point, "switch 1");
  EXPECT_EQ(movement_rows(c), (std::vector<int>{2, 3}));

  NeutralCurve falling;
  std::vector<BoundaryGradient> h;
  for (double a : {0.1, 0.2, 0.3}) add_row(falling, h, 0, a, 40 - 10 * a, -10, 2);
  const std::vector<PointMovement> e = boundary_movement(falling, h);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].kind, "edge");
  EXPECT_EQ(e[0].dalong_dp[0], 0);
  EXPECT_EQ(e[0].dmu_dp[0], 2);
}
