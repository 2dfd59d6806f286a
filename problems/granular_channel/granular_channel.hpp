#pragma once
// Rapid granular flow down a vertical channel: Wang, Jackson & Sundaresan (1997),
// "Instabilities of fully developed rapid flow of a granular material in a channel",
// J. Fluid Mech. 342, 179-197.  Derivation of every term: docs/equations.md.
//
// Fields q = (u, v, nu, T): dimensionless velocities u* = u/(g Delta)^1/2 (along the channel,
// downward, X) and v* (across, Y); solids fraction nu; grain temperature T* = rho_p T / N.
// Coordinates (X, Y) = (x, y)/Delta, Y in [-1/2, 1/2]; time tau = t (g/Delta)^1/2.
//
// Parameters (eq. 14): A = (g Delta rho_p / N)^1/2, C = d/Delta = 1/width; material e_p,
// phi' (specularity), alpha, nu_m; wall e_w; eta = (1 + e_p)/2.
//
// Interior rows, in the order of the fields:
//   u  : x-momentum (11)       v  : y-momentum (12)
//   nu : continuity (10)       T  : pseudo-thermal energy (13)
// Wall rows: u takes (15)/(17), T takes (16)/(18), v = 0; nu keeps continuity.
// Base state (19)-(21): u0(Y), nu0(Y), T0 = 1/f1(nu0) (eq. 20 integrated: sigma_yy = N), and A
// fixed by (22a): integral nu0 dY = nubar.
#include "neutral/core/problem.hpp"
#include "neutral/core/taylor.hpp"

namespace nc::granular {

// Index of each parameter in the residual's parameter vector.
enum Param { kA = 0, kWidth, kNubar, kEp, kPhi, kAlpha, kNuM, kEw, kNumParams };
enum Field { kU = 0, kV, kNu, kT, kNumFields };

// The dimensionless functions of table 1 at one point: T is a jet in (X, Y) (Jet<S>) or a
// series in nu (Taylor<V>).
template <class T>
struct ClosureSet {
  T g0, f1, f2, f3, f4, f5, f6, f7, f8;
};
template <class S>
using Closures = ClosureSet<Jet<S>>;

// Table 1 written once: nu of type T, the material parameters p of scalar type C (S for
// jets, its value type V for series).
template <class T, class C>
ClosureSet<T> closure_functions(const C* p, const T& nu) {
  const C eta = (C(1) + p[kEp]) / C(2);
  const C nu_m = p[kNuM];
  const double rpi = std::sqrt(M_PI);
  ClosureSet<T> c;
  const T r = pow(nu / nu_m, 1.0 / 3.0);
  c.g0 = 1.0 / (1.0 - r);
  // d g0 / d nu = g0^2 (1/3) (nu/nu_m)^(-2/3) / nu_m, used in f4's d/dnu [nu^2 g0].
  const T dg0 = sq(c.g0) * (r / (3.0 * nu));
  const T nu2g0_prime = 2.0 * nu * c.g0 + sq(nu) * dg0;
  c.f1 = nu * (1.0 + 4.0 * eta * nu * c.g0);
  c.f2 = (C(5.0 * rpi) * (C(2) + p[kAlpha]) / (C(288) * eta * (C(2) - eta))) *
             (1.0 / c.g0 + C(1.6) * eta * nu) * (1.0 + C(1.6) * eta * (C(3) * eta - C(2)) * nu * c.g0) +
         (C(8) * eta * (C(2) + p[kAlpha]) / C(15 * rpi)) * sq(nu) * c.g0;
  const C k3 = C(25 * rpi) / (C(16) * eta * (C(41) - C(33) * eta));
  c.f3 = k3 * ((1.0 / c.g0 + C(2.4) * eta * nu) * (1.0 + C(2.4) * eta * eta * (C(4) * eta - C(3)) * nu * c.g0) +
               (C(64.0 / (25.0 * M_PI)) * (C(41) - C(33) * eta) * eta * eta) * sq(nu) * c.g0);
  c.f4 = k3 * (1.0 / (nu * c.g0) + C(2.4) * eta) * (C(2.4) * eta * (C(2) * eta - C(1)) * (eta - C(1))) * nu2g0_prime;
  c.f5 = (C(48 / rpi) * eta * (C(1) - eta)) * sq(nu) * c.g0;
  c.f6 = (C(M_PI * std::sqrt(3.0) / 4.0) / nu_m) * nu * c.g0 / c.f3;
  c.f7 = (C(M_PI / (2.0 * std::sqrt(3.0))) / nu_m) * nu * c.g0 / c.f3;
  c.f8 = (C(M_PI / (2.0 * std::sqrt(3.0))) / nu_m) * nu * c.g0 / c.f2;
  return c;
}

// The closures on the jet nu. They depend on nu alone: on an AD scalar whose material
// parameters carry no derivatives they are evaluated once as series in nu on the scalar's
// values and applied by the chain rule (compose_series), which gives the same derivatives
// for a fraction of the AD work; otherwise on the jets themselves.
template <class S>
Closures<S> closures(const S* p, const Jet<S>& nu) {
  if constexpr (Sacado::IsADType<S>::value) {
    if (p[kEp].size() == 0 && p[kAlpha].size() == 0 && p[kNuM].size() == 0) {
      using V = typename S::value_type;
      V q[kNumParams];
      for (int k = 0; k < kNumParams; ++k) q[k] = p[k].val();
      const ClosureSet<Taylor<V>> t = closure_functions(q, Taylor<V>::variable(nu.v.val()));
      return {compose_series(nu, t.g0), compose_series(nu, t.f1), compose_series(nu, t.f2),
              compose_series(nu, t.f3), compose_series(nu, t.f4), compose_series(nu, t.f5),
              compose_series(nu, t.f6), compose_series(nu, t.f7), compose_series(nu, t.f8)};
    }
  }
  return closure_functions(p, nu);
}

class GranularChannel : public ProblemModel<GranularChannel> {
 public:
  std::string name() const override { return "granular_channel"; }
  std::string citation() const override {
    return "Wang, Jackson & Sundaresan (1997), J. Fluid Mech. 342, 179-197";
  }
  std::vector<FieldInfo> fields() const override;
  std::vector<ParamInfo> parameters() const override;
  std::vector<int> wall_rows() const override { return {kU, kV, kT}; }
  // v = 0 at the wall replaces y-momentum (variant 0, continuity kept up to the wall) or
  // continuity (variant 1, y-momentum kept).
  std::vector<std::vector<int>> wall_row_variants() const override { return {{kU, kV, kT}, {kU, kNu, kT}}; }
  std::vector<std::string> base_fields() const override { return {"u", "nu"}; }
  std::vector<int> base_rows() const override { return {kU, kT}; }
  std::vector<BaseConstraint> base_constraints() const override { return {{kA, kNubar}}; }
  void base_guess(double* p, double Y, double* b) const override;
  std::vector<std::pair<std::string, double>> base_summary(
      const double* p, const std::vector<std::vector<double>>& q, const std::vector<double>& w) const override;
  std::pair<std::string, std::string> check_parameters(const double* p) const override {
    if (p[kNubar] >= p[kNuM]) return {"nubar", "nubar < nu_m (the mean solids fraction must stay below random close packing)"};
    return {};
  }

  // Residual of (10)-(13): r = right side - left side, so that B = -d r / d q_tau.
  template <class S>
  void interior_t(const S* p, const Jet<S>* q, const S* q_t, S* r) const {
    const Jet<S>& u = q[kU];
    const Jet<S>& v = q[kV];
    const Jet<S>& nu = q[kNu];
    const Jet<S>& T = q[kT];
    const S A = p[kA];
    const S C = S(1) / p[kWidth];
    const S eta = (S(1) + p[kEp]) / S(2);
    const Closures<S> c = closures(p, nu);
    const Jet<S> sT = sqrt(T);
    const Jet<S> uX = dX(u), uY = dY(u), vX = dX(v), vY = dY(v);
    const Jet<S> div = uX + vY;
    const Jet<S> shear = uY + vX;
    const Jet<S> mu = A * C * c.f2 * sT;                                      // shear viscosity
    const Jet<S> lam = (A * C * eta * S(8.0 / (3.0 * std::sqrt(M_PI)))) * sq(nu) * c.g0 * sT;  // eta mu_b
    const Jet<S> P = c.f1 * T;                                                // pressure
    const Jet<S> rho_in = A * A * nu;                                         // inertia factor

    // (10) continuity
    r[kNu] = -(q_t[kNu] + dX(nu * u) + dY(nu * v)).v;
    // (11) x-momentum
    r[kU] = (-rho_in * (u * uX + v * uY) - rho_in * q_t[kU] + rho_in - dX(P) + dY(mu * shear) +
             dX(2.0 * mu * ((2.0 / 3.0) * uX - (1.0 / 3.0) * vY)) + dX(lam * div)).v;
    // (12) y-momentum
    r[kV] = (-rho_in * (u * vX + v * vY) - rho_in * q_t[kV] - dY(P) + dX(mu * shear) +
             dY(2.0 * mu * ((2.0 / 3.0) * vY - (1.0 / 3.0) * uX)) + dY(lam * div)).v;
    // (13) pseudo-thermal energy
    const Jet<S> T32 = T * sT;
    const Jet<S> heat_capacity = (S(1.5) * A / C) * nu;
    const Jet<S> TX = dX(T), TY = dY(T);
    r[kT] = (-heat_capacity * (u * TX + v * TY) - heat_capacity * q_t[kT] +
             dX(c.f3 * sT * TX + c.f4 * T32 * dX(nu)) + dY(c.f3 * sT * TY + c.f4 * T32 * dY(nu)) -
             c.f5 * T32 / (C * C) +
             (A / C) * (-(P * div) + mu * (sq(shear) + (4.0 / 3.0) * (sq(uX) - uX * vY + sq(vY)))) +
             (A / C) * lam * sq(div)).v;
  }

  // Wall conditions (15)-(18); side = -1 at Y = -1/2, +1 at Y = +1/2.
  template <class S>
  void wall_t(int side, const S* p, const Jet<S>* q, S* r) const {
    const Jet<S>& u = q[kU];
    const Jet<S>& nu = q[kNu];
    const Jet<S>& T = q[kT];
    const S C = S(1) / p[kWidth];
    const Closures<S> c = closures(p, nu);
    const S s = S(side);
    r[kU] = (dY(u) + s * p[kPhi] * c.f8 * u / C).v;                                   // (15), (17)
    r[kV] = q[kV].v;                                                                  // no flux through the wall
    r[kT] = (dY(T) + T * c.f4 / c.f3 * dY(nu) +
             s * ((S(1) - p[kEw] * p[kEw]) * c.f6 * T / C - p[kPhi] * p[kA] * p[kA] * c.f7 * sq(u) / C)).v;  // (16), (18)
    r[kNu] = S(0);
  }

  // Base state: u = u0, v = 0, nu = nu0, T = 1/f1(nu0)  (eq. 20 integrated).
  template <class S>
  void base_to_full_t(const S* p, const Jet<S>* b, Jet<S>* q) const {
    q[kU] = b[0];
    q[kV] = Jet<S>(S(0));
    q[kNu] = b[1];
    q[kT] = 1.0 / closures(p, b[1]).f1;
  }

  // (22a): integral of nu dY = nubar.
  template <class S>
  S constraint_integrand_t(int /*k*/, const S* /*p*/, const Jet<S>* q) const { return q[kNu].v; }
};

}  // namespace nc::granular
