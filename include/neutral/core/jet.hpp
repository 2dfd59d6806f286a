#pragma once
// Jet<S>: a field's value and its partial derivatives up to second order in (X, Y) at one
// point. Arithmetic on jets applies the product and chain rules, so a residual written in
// divergence form, d/dY[ flux(q, dq) ], is evaluated exactly without expanding it by hand.
//
// Contract: dX and dY lower the order by one. The second-order parts of their result are
// unknown and set to NaN, so a residual that differentiates three times poisons its own
// output instead of returning a silently wrong number.
#include <cmath>
#include <limits>
#include <utility>

namespace nc {

// Scalars on either side: the scalar's type is not deduced, so a double or an AD expression
// converts to S.
template <class S> struct Identity { using type = S; };
template <class S> using Scalar = typename Identity<S>::type;

template <class S>
struct Jet {
  S v{0}, x{0}, y{0}, xx{0}, xy{0}, yy{0};

  Jet() = default;
  Jet(const S& value) : v(value) {}  // NOLINT: a constant is a jet with zero derivatives
  // Each part evaluated straight into its member: on Sacado's expression templates a jet
  // operation then builds no temporary AD scalar to copy (copies of 28-direction Fads were a
  // fifth of a linearisation). The same operations in the same order as through temporaries.
  template <class A, class B, class C, class D, class E, class F>
  inline __attribute__((always_inline)) Jet(A&& v_, B&& x_, C&& y_, D&& xx_, E&& xy_, F&& yy_)
      : v(std::forward<A>(v_)),
        x(std::forward<B>(x_)),
        y(std::forward<C>(y_)),
        xx(std::forward<D>(xx_)),
        xy(std::forward<E>(xy_)),
        yy(std::forward<F>(yy_)) {}

  Jet& operator+=(const Jet& o) { v += o.v; x += o.x; y += o.y; xx += o.xx; xy += o.xy; yy += o.yy; return *this; }
  Jet& operator-=(const Jet& o) { v -= o.v; x -= o.x; y -= o.y; xx -= o.xx; xy -= o.xy; yy -= o.yy; return *this; }
};

template <class S> S jet_nan() { return S(std::numeric_limits<double>::quiet_NaN()); }

template <class S> Jet<S> dX(const Jet<S>& a) { return {a.x, a.xx, a.xy, jet_nan<S>(), jet_nan<S>(), jet_nan<S>()}; }
template <class S> Jet<S> dY(const Jet<S>& a) { return {a.y, a.xy, a.yy, jet_nan<S>(), jet_nan<S>(), jet_nan<S>()}; }

template <class S> Jet<S> operator+(const Jet<S>& a, const Jet<S>& b) {
  return {a.v + b.v, a.x + b.x, a.y + b.y, a.xx + b.xx, a.xy + b.xy, a.yy + b.yy};
}
template <class S> Jet<S> operator-(const Jet<S>& a, const Jet<S>& b) {
  return {a.v - b.v, a.x - b.x, a.y - b.y, a.xx - b.xx, a.xy - b.xy, a.yy - b.yy};
}
template <class S> Jet<S> operator-(const Jet<S>& a) { return {-a.v, -a.x, -a.y, -a.xx, -a.xy, -a.yy}; }

template <class S> Jet<S> operator*(const Jet<S>& a, const Jet<S>& b) {
  return {a.v * b.v,
          a.x * b.v + a.v * b.x,
          a.y * b.v + a.v * b.y,
          a.xx * b.v + S(2) * a.x * b.x + a.v * b.xx,
          a.xy * b.v + a.x * b.y + a.y * b.x + a.v * b.xy,
          a.yy * b.v + S(2) * a.y * b.y + a.v * b.yy};
}
template <class S> Jet<S> operator*(const Jet<S>& a, const Scalar<S>& c) { return {a.v * c, a.x * c, a.y * c, a.xx * c, a.xy * c, a.yy * c}; }
template <class S> Jet<S> operator*(const Scalar<S>& c, const Jet<S>& a) { return a * c; }
template <class S> Jet<S> operator+(const Jet<S>& a, const Scalar<S>& c) { return {a.v + c, a.x, a.y, a.xx, a.xy, a.yy}; }
template <class S> Jet<S> operator+(const Scalar<S>& c, const Jet<S>& a) { return a + c; }
template <class S> Jet<S> operator-(const Jet<S>& a, const Scalar<S>& c) { return {a.v - c, a.x, a.y, a.xx, a.xy, a.yy}; }
template <class S> Jet<S> operator-(const Scalar<S>& c, const Jet<S>& a) { return {c - a.v, -a.x, -a.y, -a.xx, -a.xy, -a.yy}; }

// f(a) for a scalar function with first and second derivatives d1 = f'(a.v), d2 = f''(a.v).
template <class S> Jet<S> compose(const Jet<S>& a, const Scalar<S>& f, const Scalar<S>& d1, const Scalar<S>& d2) {
  return {f,
          d1 * a.x,
          d1 * a.y,
          d2 * a.x * a.x + d1 * a.xx,
          d2 * a.x * a.y + d1 * a.xy,
          d2 * a.y * a.y + d1 * a.yy};
}

template <class S> Jet<S> inverse(const Jet<S>& a) {
  S r = S(1) / a.v;
  return compose(a, r, -r * r, S(2) * r * r * r);
}
template <class S> Jet<S> operator/(const Jet<S>& a, const Jet<S>& b) { return a * inverse(b); }
template <class S> Jet<S> operator/(const Jet<S>& a, const Scalar<S>& c) { return a * Scalar<S>(S(1) / c); }
template <class S> Jet<S> operator/(const Scalar<S>& c, const Jet<S>& b) { return inverse(b) * c; }

// a^p for real p, a.v > 0.
template <class S> Jet<S> pow(const Jet<S>& a, double p) {
  using std::pow;
  S f = pow(a.v, p);
  S d1 = S(p) * pow(a.v, p - 1.0);
  S d2 = S(p * (p - 1.0)) * pow(a.v, p - 2.0);
  return compose(a, f, d1, d2);
}
template <class S> Jet<S> sqrt(const Jet<S>& a) { return pow(a, 0.5); }

// Square of a jet, used often enough in the energy balance to name.
template <class S> Jet<S> sq(const Jet<S>& a) { return a * a; }

}  // namespace nc
