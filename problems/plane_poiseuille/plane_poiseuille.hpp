#pragma once
// Plane Poiseuille flow: the incompressible Navier-Stokes equations in a channel of half-width
// h, driven by a constant pressure gradient; lengths scaled by h, velocities by the centreline
// velocity, Re = U_c h / nu. Base flow U = 1 - y^2 on [-1, 1]. Linear stability of this flow is
// the Orr-Sommerfeld problem; published critical point (Orszag 1971, J. Fluid Mech. 50, 689):
// Re_c = 5772.22, alpha_c = 1.02056, c = 0.264.
//
// Fields q = (u, v, p) in primitive variables; the engine's Y in [-1/2, 1/2] is y/2, so
// d/dy = (1/2) d/dY, and X = x (the wavenumber K is alpha).
//   u : x-momentum  -(u_t + u u_x + v u_y) - p_x + (u_xx + u_yy)/Re + 2/Re = 0
//   v : y-momentum  -(v_t + u v_x + v v_y) - p_y + (v_xx + v_yy)/Re = 0
//   p : continuity   u_x + v_y = 0
// Walls (y = -+1): u = 0, v = 0 (no slip); continuity is kept up to the wall, p has no
// condition. The base state U(y) solves the x-momentum row with v = 0, p = 0: U'' = -2.
#include "neutral/core/problem.hpp"

namespace nc::poiseuille {

enum Param { kRe = 0, kNumParams };
enum Field { kU = 0, kV, kP, kNumFields };

class PlanePoiseuille : public ProblemModel<PlanePoiseuille> {
 public:
  std::string name() const override { return "plane_poiseuille"; }
  std::string citation() const override { return "Orszag (1971), J. Fluid Mech. 50, 689-703"; }
  std::vector<FieldInfo> fields() const override {
    // Symmetric class: the Tollmien-Schlichting mode, stream function even in y, so v even
    // and u, p odd.
    return {{"u", Parity::Odd}, {"v", Parity::Even}, {"p", Parity::Odd}};
  }
  std::vector<ParamInfo> parameters() const override {
    return {{"Re", ParamRole::State, 5772.22, {0.0, 1e9, false, true}, "Reynolds number U_c h / nu"}};
  }
  std::vector<int> wall_rows() const override { return {kU, kV}; }
  std::vector<std::vector<int>> wall_row_variants() const override { return {{kU, kV}, {kU, kP}}; }
  std::vector<std::string> base_fields() const override { return {"u"}; }
  std::vector<int> base_rows() const override { return {kU}; }
  std::vector<BaseConstraint> base_constraints() const override { return {}; }
  void base_guess(double*, double Y, double* b) const override { b[0] = 1.0 - 4.0 * Y * Y; }
  std::vector<std::pair<std::string, double>> base_summary(const double*, const std::vector<std::vector<double>>& q,
                                                           const std::vector<double>& w) const override {
    double flux = 0;
    for (size_t i = 0; i < w.size(); ++i) flux += w[i] * q[kU][i];
    return {{"u_center", q[kU][w.size() / 2]}, {"ubar", flux}};
  }

  template <class S>
  void interior_t(const S* p, const Jet<S>* q, const S* q_t, S* r) const {
    const S inv_re = S(1) / p[kRe];
    const Jet<S>&u = q[kU], &v = q[kV], &P = q[kP];
    // d/dy = (1/2) d/dY on the engine's half-width coordinate.
    auto dy = [](const Jet<S>& a) { return dY(a) * 0.5; };
    r[kU] = (-(u * dX(u) + v * dy(u)) - dX(P) + inv_re * (dX(dX(u)) + dy(dy(u))) + Jet<S>(S(2) * inv_re)).v - q_t[kU];
    r[kV] = (-(u * dX(v) + v * dy(v)) - dy(P) + inv_re * (dX(dX(v)) + dy(dy(v)))).v - q_t[kV];
    r[kP] = (dX(u) + dy(v)).v;
  }
  template <class S>
  void wall_t(int, const S*, const Jet<S>* q, S* r) const {
    r[kU] = q[kU].v;
    r[kV] = q[kV].v;
    r[kP] = S(0);
  }
  template <class S>
  void base_to_full_t(const S*, const Jet<S>* b, Jet<S>* q) const {
    q[kU] = b[0];
    q[kV] = Jet<S>(S(0));
    q[kP] = Jet<S>(S(0));
  }
  template <class S>
  S constraint_integrand_t(int, const S*, const Jet<S>*) const { return S(0); }
};

}  // namespace nc::poiseuille
