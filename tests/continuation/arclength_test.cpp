// LOCA pseudo-arclength continuation through the generic adapter.
#include <gtest/gtest.h>

#include <cmath>

#include "base_fixture.hpp"
#include "neutral/continuation/arclength.hpp"

using namespace nc;

namespace {
// x^3 - x - lambda = 0: an S-shaped branch with folds at lambda = -+2/(3 sqrt 3).
class Cubic : public ParametrizedSystem {
 public:
  int size() const override { return 1; }
  std::vector<std::string> parameter_names() const override { return {"lambda"}; }
  bool residual(const Eigen::VectorXd& x, const std::vector<double>& p, Eigen::VectorXd& f) const override {
    f.resize(1);
    f(0) = x(0) * x(0) * x(0) - x(0) - p[0];
    return true;
  }
  bool jacobian(const Eigen::VectorXd& x, const std::vector<double>&, Eigen::MatrixXd& J) const override {
    J.resize(1, 1);
    J(0, 0) = 3 * x(0) * x(0) - 1;
    return true;
  }
};
}  // namespace

// Starting on the lower branch at lambda = -1, arclength passes both folds and ends at
// lambda = 1 on the upper branch: x = 1.324717957... (the real root of x^3 - x - 1, the
// plastic number).
TEST(Arclength, PassesTwoFolds) {
  Cubic cubic;
  Eigen::VectorXd x0(1);
  x0(0) = -1.324717957244746;
  ArclengthOptions o;
  o.parameter = "lambda";
  o.start = -1;
  o.stop = 1;
  o.initial_step = 0.05;
  o.max_step = 0.1;
  o.max_steps = 400;
  // The S-curve turns back in lambda: ask for the far end by letting lambda roam [-1, 1].
  const ArclengthResult r = continue_arclength(cubic, x0, {-1.0}, o);
  ASSERT_TRUE(r.finished) << r.message;
  EXPECT_NEAR(r.points.back().x(0), 1.324717957244746, 1e-8);
  bool went_back = false;
  for (size_t i = 1; i < r.points.size(); ++i) went_back = went_back || r.points[i].value < r.points[i - 1].value;
  EXPECT_TRUE(went_back) << "the middle branch runs backwards in lambda";
}

// Continuation of the granular base state in nubar and in width ends on the state a direct
// solve gives there.
TEST(Arclength, GranularContinuationEndsOnTheDirectSolve) {
  granular::GranularChannel problem;
  const BaseSystem s(problem, make_chebyshev_grid(32));
  struct Leg { int param; double from, to; };
  for (const Leg leg : {Leg{granular::kNubar, 0.15, 0.45}, Leg{granular::kWidth, 33.3, 60.0}}) {
    std::vector<double> p = nc::testing::granular_params(0.15, 33.3, 0.5);
    p[leg.param] = leg.from;
    const BaseState start = solve_base_state(s, p);
    ArclengthOptions o;
    o.parameter = problem.parameters()[leg.param].name;
    o.start = leg.from;
    o.stop = leg.to;
    o.initial_step = 0.02 * (leg.to - leg.from);
    o.max_step = 0.1 * (leg.to - leg.from);
    o.tolerance = 1e-8;
    const ArclengthResult r = continue_arclength(s, start.x, start.p, o);
    ASSERT_TRUE(r.finished) << r.message;
    EXPECT_GT(r.points.size(), 3u);
    p[leg.param] = leg.to;
    const BaseState direct = solve_base_state(s, p);
    EXPECT_LT((r.points.back().x - direct.x).lpNorm<Eigen::Infinity>(), 1e-7 * direct.x.lpNorm<Eigen::Infinity>())
        << o.parameter;
  }
}
