#pragma once
// Rayleigh-Benard convection: a Boussinesq fluid between rigid plates at z = -1/2 (hot) and
// z = +1/2 (cold), lengths scaled by the depth d, time by d^2/kappa, temperature by the
// difference across the layer. Fields q = (u, w, P, T), z the channel's Y:
//   u : x-momentum  -(u_t + u u_x + w u_z)/Pr - P_x + u_xx + u_zz = 0
//   w : z-momentum  -(w_t + u w_x + w w_z)/Pr - P_z + w_xx + w_zz + Ra (T + z) = 0
//   P : continuity   u_x + w_z = 0
//   T : energy       -(T_t + u T_x + w T_z) + T_xx + T_zz = 0
// P is the pressure minus the conduction profile's hydrostatic part (hence T + z: the
// residual reads the point z).
// Walls: u = w = 0 (rigid), T = -z (fixed temperatures); continuity kept at the wall.
// Base state: conduction, T = -z, no flow. Published (Reid & Harris 1958; Chandrasekhar 1961):
// Ra_c = 1707.762, k_c = 3.1163, stationary onset (Omega real).
#include "neutral/core/problem.hpp"

namespace nc::rayleigh_benard {

enum Param { kRa = 0, kPr, kNumParams };
enum Field { kU = 0, kW, kP, kT, kNumFields };

class RayleighBenard : public ProblemModel<RayleighBenard> {
 public:
  std::string name() const override { return "rayleigh_benard"; }
  std::string citation() const override { return "Chandrasekhar (1961), Hydrodynamic and Hydromagnetic Stability, ch. II"; }
  std::vector<FieldInfo> fields() const override {
    // Symmetric class: the first convection mode, w and T even about the mid-plane.
    return {{"u", Parity::Odd}, {"w", Parity::Even}, {"P", Parity::Odd}, {"T", Parity::Even}};
  }
  std::vector<ParamInfo> parameters() const override {
    return {{"Ra", ParamRole::State, 1700.0, {0.0, 1e12, false, true}, "Rayleigh number g beta dT d^3 / (nu kappa)"},
            {"Pr", ParamRole::Material, 1.0, {0.0, 1e6, false, true}, "Prandtl number nu / kappa"}};
  }
  std::vector<int> wall_rows() const override { return {kU, kW, kT}; }
  std::vector<std::vector<int>> wall_row_variants() const override { return {{kU, kW, kT}, {kU, kP, kT}}; }
  std::vector<std::string> base_fields() const override { return {"T"}; }
  std::vector<int> base_rows() const override { return {kT}; }
  std::vector<BaseConstraint> base_constraints() const override { return {}; }
  void base_guess(double*, double Y, double* b) const override {
    b[0] = -Y;
  }
  std::vector<std::pair<std::string, double>> base_summary(const double*, const std::vector<std::vector<double>>& q,
                                                           const std::vector<double>&) const override {
    return {{"T_bottom", q[kT].front()}, {"T_top", q[kT].back()}};
  }

  template <class S>
  void interior_t(const S* p, double z, const Jet<S>* q, const S* q_t, S* r) const {
    const S inv_pr = S(1) / p[kPr];
    const Jet<S>&u = q[kU], &w = q[kW], &P = q[kP], &T = q[kT];
    r[kU] = (-(u * dX(u) + w * dY(u)) * inv_pr - dX(P) + dX(dX(u)) + dY(dY(u))).v - q_t[kU] * inv_pr;
    r[kW] = (-(u * dX(w) + w * dY(w)) * inv_pr - dY(P) + dX(dX(w)) + dY(dY(w)) + p[kRa] * (T + z)).v - q_t[kW] * inv_pr;
    r[kP] = (dX(u) + dY(w)).v;
    r[kT] = (-(u * dX(T) + w * dY(T)) + dX(dX(T)) + dY(dY(T))).v - q_t[kT];
  }
  template <class S>
  void wall_t(int side, const S*, const Jet<S>* q, S* r) const {
    r[kU] = q[kU].v;
    r[kW] = q[kW].v;
    r[kP] = S(0);
    r[kT] = q[kT].v + S(0.5 * side);   // T = 1/2 at the bottom (side -1), -1/2 at the top
  }
  template <class S>
  void base_to_full_t(const S*, const Jet<S>* b, Jet<S>* q) const {
    q[kU] = Jet<S>(S(0));
    q[kW] = Jet<S>(S(0));
    q[kP] = Jet<S>(S(0));
    q[kT] = b[0];
  }
  template <class S>
  S constraint_integrand_t(int, const S*, const Jet<S>*) const { return S(0); }
};

}  // namespace nc::rayleigh_benard
