#pragma once
// Taylor<V>: a function of one variable as its truncated Taylor series f(a + d) = c0 + c1 d +
// c2 d^2 + c3 d^3 about a point. A closure that depends on one field alone (f(nu)) is evaluated
// once on this type, then applied to that field's jet by the chain rule (compose_series): the AD
// scalar of the jet then costs a handful of operations per closure instead of the closure's
// whole expression, each operation on every AD direction.
#include <cmath>

#include "neutral/core/jet.hpp"

namespace nc {

template <class V>
struct Taylor {
  V c[4]{V(0.0), V(0.0), V(0.0), V(0.0)};

  Taylor() = default;
  Taylor(const V& value) { c[0] = value; }  // NOLINT: a constant
  static Taylor variable(const V& at) {
    Taylor t(at);
    t.c[1] = V(1.0);
    return t;
  }
};

template <class V> Taylor<V> operator+(const Taylor<V>& a, const Taylor<V>& b) {
  Taylor<V> r;
  for (int k = 0; k < 4; ++k) r.c[k] = a.c[k] + b.c[k];
  return r;
}
template <class V> Taylor<V> operator-(const Taylor<V>& a, const Taylor<V>& b) {
  Taylor<V> r;
  for (int k = 0; k < 4; ++k) r.c[k] = a.c[k] - b.c[k];
  return r;
}
template <class V> Taylor<V> operator-(const Taylor<V>& a) {
  Taylor<V> r;
  for (int k = 0; k < 4; ++k) r.c[k] = -a.c[k];
  return r;
}
template <class V> Taylor<V> operator*(const Taylor<V>& a, const Taylor<V>& b) {
  Taylor<V> r;
  r.c[0] = a.c[0] * b.c[0];
  r.c[1] = a.c[0] * b.c[1] + a.c[1] * b.c[0];
  r.c[2] = a.c[0] * b.c[2] + a.c[1] * b.c[1] + a.c[2] * b.c[0];
  r.c[3] = a.c[0] * b.c[3] + a.c[1] * b.c[2] + a.c[2] * b.c[1] + a.c[3] * b.c[0];
  return r;
}
template <class V> Taylor<V> operator*(const Taylor<V>& a, const Scalar<V>& s) {
  Taylor<V> r;
  for (int k = 0; k < 4; ++k) r.c[k] = a.c[k] * s;
  return r;
}
template <class V> Taylor<V> operator*(const Scalar<V>& s, const Taylor<V>& a) { return a * s; }
template <class V> Taylor<V> operator+(const Taylor<V>& a, const Scalar<V>& s) {
  Taylor<V> r = a;
  r.c[0] = r.c[0] + s;
  return r;
}
template <class V> Taylor<V> operator+(const Scalar<V>& s, const Taylor<V>& a) { return a + s; }
template <class V> Taylor<V> operator-(const Taylor<V>& a, const Scalar<V>& s) { return a + Scalar<V>(-s); }
template <class V> Taylor<V> operator-(const Scalar<V>& s, const Taylor<V>& a) { return -a + s; }

// 1/a by the series recursion b0 = 1/a0, b_k = -b0 sum_{j=1..k} a_j b_{k-j}.
template <class V> Taylor<V> inverse(const Taylor<V>& a) {
  Taylor<V> b;
  b.c[0] = V(1.0) / a.c[0];
  for (int k = 1; k < 4; ++k) {
    V s = a.c[1] * b.c[k - 1];
    for (int j = 2; j <= k; ++j) s = s + a.c[j] * b.c[k - j];
    b.c[k] = -b.c[0] * s;
  }
  return b;
}
template <class V> Taylor<V> operator/(const Taylor<V>& a, const Taylor<V>& b) { return a * inverse(b); }
template <class V> Taylor<V> operator/(const Taylor<V>& a, const Scalar<V>& s) { return a * Scalar<V>(V(1.0) / s); }
template <class V> Taylor<V> operator/(const Scalar<V>& s, const Taylor<V>& b) { return inverse(b) * s; }

// a^p (a0 > 0): k a0 b_k = sum_{j=1..k} ((p + 1) j - k) a_j b_{k-j}.
template <class V> Taylor<V> pow(const Taylor<V>& a, double p) {
  using std::pow;
  Taylor<V> b;
  b.c[0] = pow(a.c[0], p);
  for (int k = 1; k < 4; ++k) {
    V s = V((p + 1) * 1 - k) * a.c[1] * b.c[k - 1];
    for (int j = 2; j <= k; ++j) s = s + V((p + 1) * j - k) * a.c[j] * b.c[k - j];
    b.c[k] = s / (V(double(k)) * a.c[0]);
  }
  return b;
}
template <class V> Taylor<V> sq(const Taylor<V>& a) { return a * a; }

// f(a) for the jet a whose AD scalar S has values of type V (a.v.val()), f given by its series
// t about a.v.val(): f, f' and f'' are built as S (value and first derivatives in S's
// directions, from t's next coefficient), then composed with a's (X, Y) derivatives.
template <class S, class V> Jet<S> compose_series(const Jet<S>& a, const Taylor<V>& t) {
  const S d = a.v - a.v.val();  // zero value, a's derivatives
  const S f = t.c[0] + t.c[1] * d;
  const S f1 = t.c[1] + V(2.0) * t.c[2] * d;
  const S f2 = V(2.0) * t.c[2] + V(6.0) * t.c[3] * d;
  return compose(a, f, f1, f2);
}

}  // namespace nc
