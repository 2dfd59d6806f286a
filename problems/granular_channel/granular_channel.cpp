#include "granular_channel.hpp"

#include <cmath>

#include "neutral/core/registry.hpp"

namespace nc::granular {

std::vector<FieldInfo> GranularChannel::fields() const {
  return {{"u", Parity::Even}, {"v", Parity::Odd}, {"nu", Parity::Even}, {"T", Parity::Even}};
}

std::vector<ParamInfo> GranularChannel::parameters() const {
  const double inf = HUGE_VAL;
  // Defaults: table 2 of the paper; nu_m = 0.65 (section 2).
  using R = ParamRole;
  return {
      {"A", R::BaseUnknown, 1.0, {0.0, inf, false, false}, "(g Delta rho_p / N)^1/2, eq. (14a): a base-state unknown"},
      {"width", R::State, 33.3, {0.0, inf, false, false}, "Delta/d, channel width in particle diameters (1/C, eq. 14b)"},
      {"nubar", R::State, 0.15, {0.0, 1.0, false, false}, "mean solids fraction, eq. (22a); 0 < nubar < nu_m"},
      {"e_p", R::Material, 0.95, {0.0, 1.0, true, true}, "particle-particle coefficient of restitution (table 2)"},
      {"phi", R::Material, 0.6, {0.0, 1.0, false, true}, "specularity factor phi' of the wall, eq. (7) (table 2); phi = 0 has no steady flow"},
      {"alpha", R::Material, 1.6, {0.0, 100.0, true, true}, "parameter alpha of the stress closure, eq. (4) (table 2)"},
      {"nu_m", R::Material, 0.65, {0.0, 1.0, false, false}, "solids fraction at closest random packing (section 2)"},
      {"e_w", R::Wall, 0.5, {0.0, 1.0, true, true}, "particle-wall coefficient of restitution, eq. (8); 0.5 (a sink wall) is the wall of figure 6"},
  };
}

void GranularChannel::base_guess(double* p, double Y, double* b) const {
  // Uniform density nu = nubar: (19) then gives a parabola plus the slip of (15), and the
  // global balance of shear heating against collisional dissipation in (21) sets A.
  const double nubar = p[kNubar];
  const double C = 1.0 / p[kWidth];
  Jet<double> nu(nubar);
  const Closures<double> c = closures(p, nu);
  const double T = 1.0 / c.f1.v;
  const double f5 = std::max(c.f5.v, 1e-3);
  const double A = std::pow(12.0 * c.f2.v * f5 * T * T / (nubar * nubar), 0.25);
  p[kA] = A;
  const double slip = A * nubar / (2.0 * c.f2.v * std::sqrt(T) * p[kPhi] * c.f8.v);
  b[0] = slip + A * nubar / (c.f2.v * C * std::sqrt(T)) * (0.125 - 0.5 * Y * Y);
  b[1] = nubar;
}

std::vector<std::pair<std::string, double>> GranularChannel::base_summary(
    const double* p, const std::vector<std::vector<double>>& q, const std::vector<double>& w) const {
  double flux = 0, mass = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    flux += w[i] * q[kNu][i] * q[kU][i];
    mass += w[i] * q[kNu][i];
  }
  const size_t mid = w.size() / 2;
  return {{"A", p[kA]},
          {"ubar", flux / mass},                 // (22b)
          {"flux", flux},                        // nubar * ubar, the dimensionless volume flux
          {"u_center", q[kU][mid]},
          {"nu_center", q[kNu][mid]},
          {"T_center", q[kT][mid]},
          {"u_wall", q[kU][0]},
          {"nu_wall", q[kNu][0]},
          {"T_wall", q[kT][0]}};
}

namespace {
Presentation presentation() {
  Presentation s;
  s.profile_fields = {"u", "nu", "T"};
  s.sweep_columns = {"width", "nubar", "A", "ubar", "flux"};
  s.sweep_plot = {"ubar", "flux"};  // figure 5
  s.derived = {{"d_over_delta", "width", "d/Delta = 1/width, C of eq. (14b): the ordinate of figure 6"}};
  s.eigenfunction_field = "nu";  // the density perturbation of figures 8, 10, 12 and 14
  s.along = "nubar";             // figure 6's plane
  s.solve_for = "width";
  s.map_x = "nubar";
  s.map_y = "d_over_delta";
  return s;
}
const bool registered =
    register_problem("granular_channel", [] { return std::make_unique<GranularChannel>(); }, presentation());
}

}  // namespace nc::granular
