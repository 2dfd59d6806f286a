// The work a bordered evaluation does, by the process's work counters: what is computed once
// is not computed again at the same state (issue 9: one neutral point in 10 ms).
#include <gtest/gtest.h>

#include <random>

#include "base_fixture.hpp"
#include "neutral/core/work_counters.hpp"
#include "neutral/neutral/neutral_system.hpp"
#include "neutral/stability/adjoint_solve.hpp"
#include "neutral/stability/stability_point.hpp"

using namespace nc;
using namespace nc::granular;
using nc::testing::granular_params;

namespace {
const GranularChannel problem;
}  // namespace

// adjoint_solve runs Eigen's own three steps on the LU in place instead of on its copy: the
// same bits as lu.adjoint().solve(), entry by entry, on a random 60 x 60 complex system.
TEST(AdjointSolve, EqualsEigensAdjointSolveBitForBit) {
  std::mt19937 gen(7);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXcd A(60, 60);
  Eigen::VectorXcd b(60);
  for (int i = 0; i < 60; ++i) {
    b(i) = cd(n(gen), n(gen));
    for (int j = 0; j < 60; ++j) A(i, j) = cd(n(gen), n(gen));
  }
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(A);
  const Eigen::VectorXcd mine = adjoint_solve(lu, b), eigens = lu.adjoint().solve(b);
  for (int i = 0; i < 60; ++i) EXPECT_EQ(mine(i), eigens(i)) << "entry " << i;
  EXPECT_LT((A.adjoint() * mine - b).norm(), 1e-10 * b.norm());
}

// LOCA asks for F, the Jacobian and dF/dp at one x: the second evaluate() there returns the
// first's result (one bordered LU, not two, and the same F to the bit); a new z or new borders
// make a new LU, and the same borders set again do not.
TEST(NeutralSystem, EvaluateAtTheSamePointReusesItsLU) {
  // Any borders not orthogonal to the null vectors keep the bordered matrix regular: ones.
  const Grid g = make_chebyshev_grid(24);
  const auto p = granular_params(0.15, 33.3, 0.5);
  NeutralSystem ns(problem, g, p, kWidth, Symmetry::Symmetric);
  const int m = ns.cache().class_pencil(p, Symmetry::Symmetric).pencil.size();
  const Eigen::VectorXcd ones = Eigen::VectorXcd::Ones(m), ramp = Eigen::VectorXcd::LinSpaced(m, 1.0, 2.0);
  const Eigen::Vector3d z(-0.2, 0.68, 33.3);
  ns.set_borders(ones, ones);
  const long lus0 = work_counters().bordered_lus;
  const NeutralEvaluation a = ns.evaluate(z);
  const NeutralEvaluation b = ns.evaluate(z);
  EXPECT_EQ(work_counters().bordered_lus - lus0, 1);
  EXPECT_EQ(a.F, b.F);
  ns.evaluate(Eigen::Vector3d(z(0), 0.69, z(2)));
  EXPECT_EQ(work_counters().bordered_lus - lus0, 2);
  const NeutralEvaluation back = ns.evaluate(z);
  EXPECT_EQ(work_counters().bordered_lus - lus0, 3);
  EXPECT_EQ(a.F, back.F);  // a fresh LU at the same point: the same numbers
  ns.set_borders(ones, ones);
  ns.evaluate(z);
  EXPECT_EQ(work_counters().bordered_lus - lus0, 3);
  ns.set_borders(ramp, ones);
  const NeutralEvaluation other = ns.evaluate(z);
  EXPECT_EQ(work_counters().bordered_lus - lus0, 4);
  EXPECT_NE(a.F, other.F);
}

// A base state's Jacobian is assembled when a tangent or a warm start first needs it, once:
// inserting a state costs none, its first tangent one, a second tangent (another parameter)
// none.
TEST(PencilCache, FactorsTheBaseJacobianOnFirstUseOnly) {
  const Grid g = make_chebyshev_grid(24);
  const auto p = granular_params(0.15, 33.3, 0.5);
  const StabilityPoint pt(problem, g, p);
  PencilCache cache(problem, g);
  const long j0 = work_counters().base_jacobians;
  cache.insert(pt.state());
  EXPECT_EQ(work_counters().base_jacobians - j0, 0);
  const Eigen::VectorXd t = cache.tangent(p, kWidth);
  EXPECT_EQ(work_counters().base_jacobians - j0, 1);
  cache.tangent(p, kNubar);
  EXPECT_EQ(work_counters().base_jacobians - j0, 1);
  EXPECT_GT(t.norm(), 0.0);
}
