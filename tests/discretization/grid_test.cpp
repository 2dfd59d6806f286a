// Differentiation matrices and quadrature: exact on polynomials (Chebyshev) and of the stated
// order (finite differences).
#include <gtest/gtest.h>

#include <cmath>

#include "neutral/discretization/grid.hpp"

using namespace nc;

TEST(Grid, ChebyshevIsExactOnPolynomials) {
  const Grid g = make_chebyshev_grid(16);
  Eigen::VectorXd f = g.y.array().pow(7) - 2 * g.y.array().square();
  Eigen::VectorXd d1 = 7 * g.y.array().pow(6) - 4 * g.y.array();
  Eigen::VectorXd d2 = 42 * g.y.array().pow(5) - 4.0;
  EXPECT_LT((g.D1 * f - d1).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT((g.D2 * f - d2).lpNorm<Eigen::Infinity>(), 1e-10);
  // integral of y^6 - 2 y^2 over [-1/2, 1/2] = 2 (1/2)^7/7 - 4 (1/2)^3/3
  const double exact = 2 * std::pow(0.5, 7) / 7 - 4 * std::pow(0.5, 3) / 3;
  EXPECT_NEAR(g.w.dot(Eigen::VectorXd(g.y.array().pow(6) - 2 * g.y.array().square())), exact, 1e-15);
  for (int j = 0; j <= g.N; ++j) EXPECT_EQ(g.y(j), -g.y(g.N - j));
}

TEST(Grid, FiniteDifferencesConvergeAtTheirOrder) {
  for (int order : {2, 4, 6}) {
    double err[2];
    for (int k = 0; k < 2; ++k) {
      const Grid g = make_fd_grid(k ? 80 : 40, order);
      Eigen::VectorXd f = (3 * g.y.array()).sin();
      Eigen::VectorXd d2 = -9 * (3 * g.y.array()).sin();
      err[k] = (g.D2 * f - d2).lpNorm<Eigen::Infinity>();
    }
    // Halving h divides the error by 2^order; one-sided rows of D2 near the walls are one order
    // better than needed, so the observed rate is at least the order less a margin of 0.3.
    EXPECT_GT(std::log2(err[0] / err[1]), order - 0.3) << "order " << order;
  }
}
