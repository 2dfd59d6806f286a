// The closures of table 1 by series in nu and the chain rule (closures, the AD fast path)
// against the same formulas evaluated on the jets themselves (closure_functions): two
// independent routes to every value and every AD derivative, equal to round-off.
#include <gtest/gtest.h>

#include <cmath>

#include "granular_channel/granular_channel.hpp"

using namespace nc;
using namespace nc::granular;

namespace {

std::vector<double> params(double e_p) {
  std::vector<double> p(kNumParams, 0.0);
  p[kA] = 1.7, p[kWidth] = 40, p[kNubar] = 0.3, p[kEp] = e_p, p[kPhi] = 0.6, p[kAlpha] = 1.1, p[kNuM] = 0.65, p[kEw] = 0.9;
  return p;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

// Each closure's six jet components, value and AD derivatives.
template <class F>
void expect_same(const Closures<F>& fast, const Closures<F>& slow, int directions, double tol) {
  const Jet<F>* a = &fast.g0;
  const Jet<F>* b = &slow.g0;
  for (int k = 0; k < 9; ++k) {
    const F* x = &a[k].v;
    const F* y = &b[k].v;
    for (int c = 0; c < 6; ++c) {
      EXPECT_LT(rel(Sacado::ScalarValue<F>::eval(x[c]), Sacado::ScalarValue<F>::eval(y[c])), tol) << "closure " << k << " component " << c;
      for (int d = 0; d < directions; ++d)
        EXPECT_LT(rel(Sacado::ScalarValue<F>::eval(x[c].dx(d)), Sacado::ScalarValue<F>::eval(y[c].dx(d))), tol)
            << "closure " << k << " component " << c << " direction " << d << ": " << Sacado::ScalarValue<F>::eval(x[c].dx(d))
            << " vs " << Sacado::ScalarValue<F>::eval(y[c].dx(d)) << " (value " << Sacado::ScalarValue<F>::eval(y[0]) << ")";
    }
  }
}

}  // namespace

// nu's jet at nu = 0.05, 0.35 and 0.6, each component an AD direction of its own, as in the
// pencil's linearisation: agreement to 1e-12 relative (round-off of two operation orders).
// At 0.6, near nu_m = 0.65 (g0 = 38, 1 - (nu/nu_m)^1/3 = 0.026), the third derivatives (the
// second-order components' derivative in nu's value) carry more: against 40-digit references
// (mpmath.diff of the same formulas), f8's d/dnu of its YY component, exact -4.2614007547456171,
// is -4.2614007546764654 by the series and -4.2614007547126675 by the jets (1.6e-11 and 7.7e-12
// relative), f6's 1.7125417492210135 is off by 8.8e-12 and 6.6e-12: 5e-11 there.
TEST(GranularClosures, SeriesInNuMatchTheJetsOnFad) {
  for (double nu0 : {0.05, 0.35, 0.6}) {
    const std::vector<double> pd = params(0.95);
    std::vector<Fad> p(pd.begin(), pd.end());
    const double comp[6] = {nu0, 0.3, -1.2, 0.05, 0.7, 4.0};
    Jet<Fad> nu;
    Fad* c = &nu.v;
    for (int k = 0; k < 6; ++k) c[k] = Fad(6, k, comp[k]);
    const Closures<Fad> fast = closures(p.data(), nu), slow = closure_functions(p.data(), nu);
    expect_same(fast, slow, 6, nu0 < 0.5 ? 1e-12 : 5e-11);
    if (nu0 == 0.6) {
      EXPECT_NEAR(fast.f8.yy.dx(0), -4.2614007547456171, 2e-11 * 4.26);
      EXPECT_NEAR(slow.f8.yy.dx(0), -4.2614007547456171, 2e-11 * 4.26);
      EXPECT_NEAR(fast.f6.yy.dx(0), 1.7125417492210135, 2e-11 * 1.71);
    }
    if (nu0 == 0.05) EXPECT_NEAR(fast.f8.yy.dx(0), -16103.044291743119, 1e-12 * 16103.0);
  }
}

// The nested scalar of the class pencil's derivatives along the base tangent: the values carry
// tangent directions (nu's and e_p's), the outer AD directions are the jet's.
TEST(GranularClosures, SeriesInNuMatchTheJetsOnTangentFad) {
  const std::vector<double> pd = params(0.9);
  std::vector<TangentFad> p;
  for (int k = 0; k < kNumParams; ++k) {
    TangentScalar v(2, pd[k]);
    if (k == kEp) v.fastAccessDx(1) = 1.0;
    p.emplace_back(v);
  }
  const double comp[6] = {0.3, 0.2, -0.8, 0.1, 0.4, 2.5};
  Jet<TangentFad> nu;
  TangentFad* c = &nu.v;
  for (int k = 0; k < 6; ++k) {
    TangentScalar v(2, comp[k]);
    v.fastAccessDx(0) = 0.1 * (k + 1);
    c[k] = TangentFad(6, k, v);
  }
  const Closures<TangentFad> fast = closures(p.data(), nu), slow = closure_functions(p.data(), nu);
  const Jet<TangentFad>* a = &fast.g0;
  const Jet<TangentFad>* b = &slow.g0;
  for (int k = 0; k < 9; ++k) {
    const TangentFad* x = &a[k].v;
    const TangentFad* y = &b[k].v;
    for (int m = 0; m < 6; ++m) {
      for (int t = 0; t < 2; ++t) EXPECT_LT(rel(x[m].val().dx(t), y[m].val().dx(t)), 1e-12) << k << " " << m << " tangent " << t;
      for (int d = 0; d < 6; ++d) {
        EXPECT_LT(rel(x[m].dx(d).val(), y[m].dx(d).val()), 1e-12) << k << " " << m << " direction " << d;
        for (int t = 0; t < 2; ++t)
          EXPECT_LT(rel(x[m].dx(d).dx(t), y[m].dx(d).dx(t)), 1e-12) << k << " " << m << " direction " << d << " tangent " << t;
      }
    }
  }
}

// Material parameters with derivatives of their own take the jets' route (closures equals
// closure_functions exactly), and the derivative in e_p is there.
TEST(GranularClosures, ParametersWithDerivativesTakeTheJets) {
  const std::vector<double> pd = params(0.95);
  std::vector<Fad> p(pd.begin(), pd.end());
  p[kEp] = Fad(7, 6, pd[kEp]);
  const double comp[6] = {0.3, 0.3, -1.2, 0.05, 0.7, 4.0};
  Jet<Fad> nu;
  Fad* c = &nu.v;
  for (int k = 0; k < 6; ++k) c[k] = Fad(7, k, comp[k]);
  const Closures<Fad> a = closures(p.data(), nu), b = closure_functions(p.data(), nu);
  EXPECT_EQ(a.f2.v.val(), b.f2.v.val());
  EXPECT_EQ(a.f2.v.dx(6), b.f2.v.dx(6));
  EXPECT_NE(a.f2.v.dx(6), 0.0);
}
