// Jet arithmetic against derivatives worked out by hand for f(X, Y) = (X^2 Y + 3)^(1/3) / (1 + X Y).
#include <gtest/gtest.h>

#include <cmath>

#include "neutral/core/jet.hpp"

using nc::Jet;

TEST(Jet, SecondDerivativesOfAComposite) {
  const double X = 0.7, Y = -0.4;
  const Jet<double> x(X, 1, 0, 0, 0, 0), y(Y, 0, 1, 0, 0, 0);
  const Jet<double> f = pow(x * x * y + 3.0, 1.0 / 3.0) / (1.0 + x * y);
  // Reference by central differences of the closed form: truncation h^2 f3/6 with the third
  // derivative f3 ~ 10, so h = 1e-5 (error ~ 2e-10, round-off ~ 1e-11) for first and h = 1e-4
  // (error ~ 1e-7) for second derivatives.
  auto F = [](double a, double b) { return std::cbrt(a * a * b + 3.0) / (1.0 + a * b); };
  const double h1 = 1e-5, h = 1e-4;
  EXPECT_NEAR(f.v, F(X, Y), 1e-15);
  EXPECT_NEAR(f.x, (F(X + h1, Y) - F(X - h1, Y)) / (2 * h1), 1e-8);
  EXPECT_NEAR(f.y, (F(X, Y + h1) - F(X, Y - h1)) / (2 * h1), 1e-8);
  EXPECT_NEAR(f.xx, (F(X + h, Y) - 2 * F(X, Y) + F(X - h, Y)) / (h * h), 1e-6);
  EXPECT_NEAR(f.yy, (F(X, Y + h) - 2 * F(X, Y) + F(X, Y - h)) / (h * h), 1e-6);
  EXPECT_NEAR(f.xy, (F(X + h, Y + h) - F(X + h, Y - h) - F(X - h, Y + h) + F(X - h, Y - h)) / (4 * h * h), 1e-6);
}

TEST(Jet, DerivativeOfADerivativeUsesOnlyKnownParts) {
  const Jet<double> y(0.3, 0, 1, 0, 0, 0);
  const Jet<double> g = y * y * y;           // g = Y^3
  EXPECT_DOUBLE_EQ(dY(dY(g)).v, 6 * 0.3);    // g'' = 6Y: valid, second order
  EXPECT_TRUE(std::isnan(dY(dY(g)).y));      // a third derivative is not known: NaN, not a wrong number
}
